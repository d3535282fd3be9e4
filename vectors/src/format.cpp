// quadcheck vectors: file format (being written).
