"""quadcheck render: the kernel's picture, the truth's and the error map
(data: render::image_json). The two shaded pictures are written one pixel per
ray; the error map and the side-by-side figure carry titles and a colour bar."""
import numpy as np
from matplotlib.colors import ListedColormap

from qcplot import args, plt, save


def main():
    data, out = args()
    w, h = data["width"], data["height"]
    kernel = np.array(data["kernel_rgb"], dtype=np.uint8).reshape(h, w, 3)
    truth = np.array(data["truth_rgb"], dtype=np.uint8).reshape(h, w, 3)
    err = np.array([np.nan if e is None else e for e in data["error_bits"]], dtype=float).reshape(h, w)
    diff = data["different_hit_value"]
    for name, img in (("render-kernel.png", kernel), ("render-truth.png", truth)):
        plt.imsave(f"{out}/{name}", img, metadata={"Software": None})
        print(name)
    same = np.where(err == diff, np.nan, err)
    other = np.where(err == diff, 1.0, np.nan)

    # The scale: 0 to the worst same-hit error (at least 8 bits), so that the
    # few bits of a good picture still show.
    vmax = max(8.0, float(np.ceil(data["max_bits_same_hit"])))

    def heat(ax, fig):
        ax.set_facecolor("#202020")
        im = ax.imshow(same, cmap="inferno", vmin=0, vmax=vmax, interpolation="nearest")
        ax.imshow(other, cmap=ListedColormap(["#00e5ff"]), vmin=0, vmax=1, interpolation="nearest")
        fig.colorbar(im, ax=ax, label="bits of t vs truth (cyan: other quadric or miss)")
        ax.set_title("error per pixel")

    fig, ax = plt.subplots(figsize=(6.4, 5), constrained_layout=True)
    heat(ax, fig)
    ax.set_xlabel("column")
    ax.set_ylabel("row")
    save(fig, out, "render-error.png")

    fig, axes = plt.subplots(1, 3, figsize=(15, 4.8), constrained_layout=True)
    fig.suptitle("%s, %d x %d rays, profile %s, %d quadrics in %d batch(es) of %d"
                 % (data["scene"], w, h, data["profile"], data["quadrics"], data["batches"], data["batch_size"]))
    axes[0].imshow(kernel, interpolation="nearest")
    axes[0].set_title("kernel (core model)")
    axes[1].imshow(truth, interpolation="nearest")
    axes[1].set_title("truth (oracle reference (b))")
    heat(axes[2], fig)
    for a in axes:
        a.set_xticks([])
        a.set_yticks([])
    save(fig, out, "render.png")


main()
