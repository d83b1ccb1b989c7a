#!/usr/bin/env python3
"""Render a PNG from a JSON plot description written by lazo (host/plot/plot.hpp).

usage: lazo_plot.py SPEC.json, or lazo_plot.py - (the spec on stdin)

lazo hands the image over as a file descriptor ("output_fd": 3, "format": "png"), so the helper
opens no file by name that another process could swap; "output": "x.png" names a file instead.

{"output": "x.png", "title": "...", "width": 10, "height": 6, "sharex": true,
 "panels": [{"ylabel": "V", "xlabel": "t (s)", "xscale": "linear", "yscale": "linear",
             "series": [{"x": [...], "y": [...], "label": "y", "style": "-", "step": false}],
             "hlines": [{"y": 1.0, "label": "", "style": ":"}],
             "vlines": [{"x": 4.6, "label": "", "style": "--"}],
             "points": [{"x": 1, "y": 2, "label": "peak", "marker": "o"}],
             "bands": [{"y0": 0.98, "y1": 1.02, "label": "2 %"}],
             "fills": [{"x": [...], "y0": [...], "y1": [...], "step": true, "label": "2 % band"}],
             "legend": true, "legend_loc": "best", "legend_outside": false, "aspect_equal": false}]}
"""
import json
import os
import sys


def main():
    if len(sys.argv) != 2 or sys.argv[1] in ("-h", "--help"):
        print(__doc__)
        return 0 if len(sys.argv) == 2 else 2
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("lazo_plot: matplotlib is missing (apt-get install python3-matplotlib)", file=sys.stderr)
        return 3
    if sys.argv[1] == "-":
        spec = json.load(sys.stdin)
    else:
        with open(sys.argv[1]) as f:
            spec = json.load(f)
    panels = spec["panels"]
    fig, axes = plt.subplots(len(panels), 1, figsize=(spec.get("width", 10), spec.get("height", 3.2 * len(panels))),
                             sharex=spec.get("sharex", False), squeeze=False)
    for ax, p in zip(axes[:, 0], panels):
        for s in p.get("series", []):
            kw = {"label": s.get("label") or None}
            if s.get("color"):
                kw["color"] = s["color"]
            if s.get("step"):
                ax.step(s["x"], s["y"], s.get("style", "-"), where="post", **kw)
            else:
                ax.plot(s["x"], s["y"], s.get("style", "-"), **kw)
        for b in p.get("fills", []):
            ax.fill_between(b["x"], b["y0"], b["y1"], step="post" if b.get("step") else None,
                            alpha=b.get("alpha", 0.2), color=b.get("color", "tab:green"),
                            linewidth=0, label=b.get("label") or None)
        for b in p.get("bands", []):
            ax.axhspan(b["y0"], b["y1"], alpha=0.15, color=b.get("color", "tab:green"), label=b.get("label") or None)
        for h in p.get("hlines", []):
            ax.axhline(h["y"], linestyle=h.get("style", ":"), color=h.get("color", "gray"), label=h.get("label") or None)
        for v in p.get("vlines", []):
            ax.axvline(v["x"], linestyle=v.get("style", "--"), color=v.get("color", "gray"), label=v.get("label") or None)
        for pt in p.get("points", []):
            ax.plot([pt["x"]], [pt["y"]], pt.get("marker", "o"), label=pt.get("label") or None)
        ax.set_xscale(p.get("xscale", "linear"))
        ax.set_yscale(p.get("yscale", "linear"))
        if p.get("xlim"):
            ax.set_xlim(*p["xlim"])
        if p.get("ylim"):
            ax.set_ylim(*p["ylim"])
        if p.get("aspect_equal"):
            ax.set_aspect("equal", adjustable="datalim")
        ax.set_ylabel(p.get("ylabel", ""))
        ax.set_xlabel(p.get("xlabel", ""))
        if p.get("title"):
            ax.set_title(p["title"])
        ax.grid(True, which="both", alpha=0.3)
        if p.get("legend", True) and ax.get_legend_handles_labels()[0]:
            if p.get("legend_outside"):
                ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize="small")
            else:
                ax.legend(loc=p.get("legend_loc", "best"), fontsize="small")
    if spec.get("title"):
        # tight_layout leaves the figure title out: keep a strip of 0.25 in for it, or it
        # overlaps the first panel's title.
        fig.suptitle(spec["title"])
        fig.tight_layout(rect=(0, 0, 1, 1 - 0.25 / fig.get_figheight()))
    else:
        fig.tight_layout()
    if "output_fd" in spec:
        with os.fdopen(spec["output_fd"], "wb") as out:
            fig.savefig(out, format=spec.get("format", "png"), dpi=spec.get("dpi", 110))
    else:
        fig.savefig(spec["output"], dpi=spec.get("dpi", 110))
    return 0


if __name__ == "__main__":
    sys.exit(main())
