#!/usr/bin/env python3
"""Fig. 4: -dh/dt against h for caution on and off, with alpha(h) and alpha_c(h).
The y axis is inverted as in the paper's Fig. 4 ("Note that the y-axis is inverted"): -dh/dt grows
downwards, so a faster approach to the boundary sits lower and the CBF condition
-dh/dt <= alpha(h) (or alpha_c(h) with caution) holds on and above the run's dashed line. The lines are drawn over the samples
(zorder), thin and dark over wider, lighter dots: the cautious run's samples lie along alpha_c(h)
and hid it.
Usage: fig4.py SAMPLES_JSON OUT_PNG  (written by `semsafe bench fig4`)."""
from plot_io import plt, read_input, save


def class_k(alpha, h, weight):
    shaped = [x * abs(x) for x in h] if alpha["shape"] == "quadratic" else list(h)
    return [weight * alpha["gamma"] * v for v in shaped]


def main():
    data = read_input("usage: fig4.py SAMPLES_JSON OUT_PNG")
    fig, ax = plt.subplots(figsize=(5.4, 4.0))
    colours = {True: "tab:red", False: "tab:blue"}
    for case in data["cases"]:
        cautious = case["weight"] < 1.0
        ax.scatter(case["h"], case["rate"], s=14, alpha=0.6, linewidths=0, color=colours[cautious], zorder=1,
                   label="-dh/dt, %s (w = %g)" % (case["label"], case["weight"]))
    grid = [data["h_max"] * i / 200 for i in range(201)]
    # Thin and dark over the wider, lighter dots: both the bound and the samples along it show.
    ax.plot(grid, class_k(data["alpha"], grid, 1.0), "--", color="navy", linewidth=1.0, zorder=3, label="alpha(h)")
    ax.plot(grid, class_k(data["alpha"], grid, data["caution_weight"]), "--", color="darkred", linewidth=1.0,
            zorder=3, label="alpha_c(h) = %g alpha(h)" % data["caution_weight"])
    ax.set_xlim(0, data["h_max"])
    ax.set_ylim(0, 1.1 * class_k(data["alpha"], [data["h_max"]], 1.0)[0])
    ax.invert_yaxis()
    ax.set_xlabel("h_sem (%s)" % data["envelope"])
    ax.set_ylabel("-dh/dt (1/s), axis inverted")
    ax.set_title("books scene, cup of water: caution on vs off", fontsize=10)
    fig.text(0.5, 0.01, "y axis inverted as in the paper's Fig. 4: a faster approach is lower. The CBF condition,\n"
             "-dh/dt <= alpha(h) (caution off) or alpha_c(h) (on), holds on and above the run's dashed line",
             ha="center", va="bottom", fontsize=7, color="0.25")
    ax.legend(fontsize=7, loc="lower left")
    fig.tight_layout(rect=(0, 0.07, 1, 1))
    save(fig, dpi=150)


if __name__ == "__main__":
    main()
