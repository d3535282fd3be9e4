"""Campaign pictures: per camera scene, each pixel's divergence class and the
error bits of its t, side by side (data: reports::ImagePicture::json)."""
import numpy as np
from matplotlib.colors import ListedColormap
from matplotlib.patches import Patch

from qcplot import args, class_colour, plt, save


def main():
    data, out = args()
    for sc in data["scenes"]:
        rows, cols = sc["rows"], sc["cols"]
        classes = sorted({p[2] for p in sc["pixels"]})
        code = {c: k for k, c in enumerate(classes)}
        cls = np.full((rows, cols), np.nan)
        bits = np.full((rows, cols), np.nan)
        for r, c, name, b in sc["pixels"]:
            cls[r, c] = code[name]
            bits[r, c] = b
        fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4.8), constrained_layout=True)
        fig.suptitle(sc["title"])
        a1.imshow(cls, cmap=ListedColormap([class_colour(c) for c in classes]), vmin=-0.5,
                  vmax=len(classes) - 0.5, interpolation="nearest")
        a1.set_title("class per pixel (%d x %d rays)" % (cols, rows))
        a1.legend(handles=[Patch(color=class_colour(c), label=c) for c in classes], loc="upper left",
                  bbox_to_anchor=(1.01, 1.0), fontsize=8)
        im = a2.imshow(bits, cmap="gray_r", vmin=0, vmax=32, interpolation="nearest")
        a2.set_title("error of t, bits vs the exact-arithmetic kernel")
        fig.colorbar(im, ax=a2, label="bits (0..32)")
        for a in (a1, a2):
            a.set_xlabel("column")
            a.set_ylabel("row")
        save(fig, out, sc["file"])


main()
