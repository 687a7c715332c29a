#!/usr/bin/env python3
"""Fig. 5 box plot: TCP angular speed, dry sponge (rotation free) vs cup of water (constrained).
Usage: fig5.py SAMPLES_JSON OUT_PNG  (written by `semsafe bench fig5`)."""
from plot_io import plt, read_input, save


def main():
    data = read_input("usage: fig5.py SAMPLES_JSON OUT_PNG")
    fig, ax = plt.subplots(figsize=(4, 3.2))
    box = ax.boxplot([data["dry sponge"], data["cup of water"]], labels=["dry sponge", "cup of water"],
                     showfliers=False, patch_artist=True)
    for patch, colour in zip(box["boxes"], ["tab:blue", "tab:red"]):
        patch.set_facecolor(colour)
        patch.set_alpha(0.5)
    ax.set_ylabel("end-effector angular speed (rad/s)")
    ax.set_title("books scene, semantic filter")
    fig.tight_layout()
    save(fig, dpi=150)


if __name__ == "__main__":
    main()
