#!/usr/bin/env python3
"""Fig. 6: normalised semantic CBF value of each kitchen task's hazard over time, semantic filter
(blue) vs geometric filter (grey), one subplot per task; below 0 the unsafe region's envelope is
entered. Usage: fig6.py SERIES_JSON OUT_PNG  (written by `semsafe bench kitchen`)."""
from plot_io import plt, read_input, save

COLOURS = {"semantic": "tab:blue", "geometric": "tab:gray", "none": "tab:orange"}


def main():
    data = read_input("usage: fig6.py SERIES_JSON OUT_PNG")
    tasks = list(data.keys())
    fig, axes = plt.subplots(1, len(tasks), figsize=(3.2 * len(tasks), 3.0), sharey=True, squeeze=False)
    for ax, task in zip(axes[0], tasks):
        for filt in ("geometric", "semantic"):
            for i, run in enumerate(data[task].get(filt, [])):
                clipped = [max(-0.25, min(1.1, v)) for v in run["h_norm"]]
                ax.plot(run["t"], clipped, color=COLOURS[filt], alpha=0.7, linewidth=1,
                        label=filt if i == 0 else None)
        ax.axhline(0.0, color="k", linewidth=0.8)
        ax.set_ylim(-0.27, 1.12)
        ax.set_title(task.replace("_", " "), fontsize=9)
        ax.set_xlabel("t (s)")
    axes[0][0].set_ylabel("h / h_ref (clipped to [-0.25, 1.1])")
    axes[0][0].legend(fontsize=7)
    fig.tight_layout()
    save(fig, dpi=120)


if __name__ == "__main__":
    main()
