// quadcheck oracle (being written).
