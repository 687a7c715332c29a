#!/usr/bin/env python3
"""Fig. 4: -dh/dt against h for caution on and off, with alpha(h) and alpha_c(h); y axis inverted
like the paper's. Usage: fig4.py SAMPLES_JSON OUT_PNG  (written by `semsafe bench fig4`)."""
from plot_io import plt, read_input, save


def class_k(alpha, h, weight):
    shaped = [x * abs(x) for x in h] if alpha["shape"] == "quadratic" else list(h)
    return [weight * alpha["gamma"] * v for v in shaped]


def main():
    data = read_input("usage: fig4.py SAMPLES_JSON OUT_PNG")
    fig, ax = plt.subplots(figsize=(5, 3.6))
    colours = {True: "tab:red", False: "tab:blue"}
    for case in data["cases"]:
        cautious = case["weight"] < 1.0
        ax.scatter(case["h"], case["rate"], s=6, alpha=0.6, color=colours[cautious],
                   label="-dh/dt, %s (w = %g)" % (case["label"], case["weight"]))
    grid = [data["h_max"] * i / 200 for i in range(201)]
    ax.plot(grid, class_k(data["alpha"], grid, 1.0), "--", color="tab:blue", label="alpha(h)")
    ax.plot(grid, class_k(data["alpha"], grid, data["caution_weight"]), "--", color="tab:red",
            label="alpha_c(h) = %g alpha(h)" % data["caution_weight"])
    ax.set_xlim(0, data["h_max"])
    ax.set_ylim(0, 1.1 * class_k(data["alpha"], [data["h_max"]], 1.0)[0])
    ax.invert_yaxis()
    ax.set_xlabel("h_sem (%s)" % data["envelope"])
    ax.set_ylabel("-dh/dt (1/s)")
    ax.set_title("books scene, cup of water: caution on vs off")
    ax.legend(fontsize=7)
    fig.tight_layout()
    save(fig, dpi=150)


if __name__ == "__main__":
    main()
