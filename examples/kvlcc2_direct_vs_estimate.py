"""KVLCC2-like tanker: the paper's estimate (3.9) against the BEM on the hull itself.

    python3 examples/kvlcc2_direct_vs_estimate.py --out OUTDIR [--resolutions 20 8 40 16 80 32]

Writes OUTDIR/kvlcc2_direct_vs_estimate.csv (one row per h/d, limit, quantity) and
OUTDIR/kvlcc2_direct_vs_estimate.png. The hull is ``shallowmass.mesh.kvlcc2_like()``
(L 320 m, B 58 m, d 20.8 m, C_b 0.8098), meshed at three resolutions (each doubling the
panels in both directions). Columns:

- estimate_bem / estimate_paper: eq. (3.9) through the shipped BEM ellipsoid table and
  through the paper's own Fig. 10 transcription;
- direct_<panels>: k from hull_table on each mesh; direct = the finest;
- order: observed convergence order log((k1 - k2)/(k2 - k3))/log(r) from the three meshes
  (r the panel-size ratio, 2 by default);
- direct_richardson = finest + (finest - middle)/(r^2 - 1) (second order);
- direct_error = |finest - middle| (the table's conservative estimate);
- rel_difference = (estimate_bem - direct_richardson)/direct_richardson.
The numbers are quoted in docs/hull.md.
"""
from __future__ import annotations

import argparse
import csv
import math
import pathlib
import sys
import time
import warnings


H_OVER_D = (1.2, 1.5, 2.0, 3.0, 5.0)
QUANTITIES = (("zero", "11"), ("zero", "22"), ("zero", "66"),
              ("infinite", "11"), ("infinite", "22"), ("infinite", "33"), ("infinite", "66"))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", required=True, help="output directory")
    ap.add_argument("--resolutions", type=int, nargs=6, default=(20, 8, 40, 16, 80, 32),
                    metavar="N", help="three (n_x, n_girth) pairs, coarse to fine")
    args = ap.parse_args(argv)

    from shallowmass.errors import AccuracyWarning
    from shallowmass.tables.estimate import estimate_ship
    from shallowmass.tables.hull import hull_table
    from shallowmass.mesh import kvlcc2_like, offsets_mesh
    from shallowmass.tables import KTable, load_table

    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    off = kvlcc2_like()
    vol = off.volume()
    res = [tuple(args.resolutions[i:i + 2]) for i in (0, 2, 4)]
    tables, panels, seconds = [], [], []
    for nx, ng in res:
        mesh = offsets_mesh(off, n_x=nx, n_girth=ng, name="kvlcc2-like")
        t0 = time.perf_counter()
        tab = hull_table(mesh, h_over_d=H_OVER_D, volume=vol, progress=True)
        seconds.append(time.perf_counter() - t0)
        tables.append(tab)
        panels.append(mesh.n_panels_full)
        print(f"{nx} x {ng}: {mesh.n_panels_full} panels, {seconds[-1]:.1f} s", file=sys.stderr)
    ds = tables[-1].dataset
    L, B, d, Cb = (float(ds.attrs[k]) for k in ("hull_L", "hull_B", "hull_d", "hull_Cb"))
    bem_tab, paper_tab = load_table(), KTable.from_paper_csv()
    rows = []
    for ih, hd in enumerate(H_OVER_D):
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", AccuracyWarning)
            est = estimate_ship(L, B, d, Cb, hd * d, table=bem_tab)
            est_p = estimate_ship(L, B, d, Cb, hd * d, table=paper_tab)
        for limit, pair in QUANTITIES:
            k = [float(t.dataset["k"].sel(limit=limit, pair=pair).values[0, 0, ih]) for t in tables]
            d1, d2 = k[1] - k[0], k[2] - k[1]
            # refinement ratio in panel size from the panel counts (2 for the default)
            r = math.sqrt(panels[2] / panels[1])
            order = math.log(d1 / d2) / math.log(r) if d1 * d2 > 0 else math.nan
            rich = k[2] + d2 / (r * r - 1.0)
            e = est[limit][f"k{pair}"]
            row = {"h_over_d": hd, "h_e_over_d": est["h_e_over_d"], "limit": limit, "quantity": f"k{pair}",
                   "estimate_bem": e, "estimate_paper": est_p[limit][f"k{pair}"]}
            for p, v in zip(panels, k):
                row[f"direct_{p}"] = v
            row.update({"direct": k[2], "direct_error": abs(d2), "order": order, "direct_richardson": rich,
                        "rel_difference": (e - rich) / rich})
            rows.append(row)
    csv_path = out / "kvlcc2_direct_vs_estimate.csv"
    tmp = csv_path.with_suffix(".csv.tmp")
    with open(tmp, "w", newline="", encoding="utf-8") as fh:
        w = csv.DictWriter(fh, fieldnames=list(rows[0]), lineterminator="\n")
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.6g}" if isinstance(v, float) else v) for k, v in r.items()})
    tmp.replace(csv_path)
    png = _plot(rows, panels, out / "kvlcc2_direct_vs_estimate.png")
    print(f"panels {panels}, seconds {[round(s, 1) for s in seconds]}; L/B {L / B:.4f} B/d {B / d:.4f} Cb {Cb:.4f}")
    print(f"wrote {csv_path} and {png}")
    for r in rows:
        print(f"h/d {r['h_over_d']:4.2f} {r['limit']:>8} {r['quantity']}: est {r['estimate_bem']:.4f} "
              f"(paper chart {r['estimate_paper']:.4f})  direct {r['direct']:.4f} +- {r['direct_error']:.4f} "
              f"(order {r['order']:.2f}, Richardson {r['direct_richardson']:.4f})  "
              f"diff {100 * r['rel_difference']:+.1f} %")
    return 0


def _plot(rows, panels, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(2, 4, figsize=(15, 7), sharex=True)
    for ax, (limit, pair) in zip(axes.ravel(), QUANTITIES):
        sel = [r for r in rows if r["limit"] == limit and r["quantity"] == f"k{pair}"]
        h = [r["h_over_d"] for r in sel]
        ax.plot(h, [r["estimate_bem"] for r in sel], "b-", label="estimate (3.9), BEM ellipsoid table")
        ax.plot(h, [r["estimate_paper"] for r in sel], "b:", label="estimate (3.9), paper Fig. 10")
        # the finest mesh with |finest - middle| as error bar: the observed order is irregular
        # in several cells, so the Richardson value is listed in the CSV but not plotted
        ax.errorbar(h, [r["direct"] for r in sel], yerr=[r["direct_error"] for r in sel], fmt="ko",
                    capsize=3, label=f"BEM on the hull ({panels[-1]} panels)")
        ax.set_title(f"k{pair}, K = {'0' if limit == 'zero' else 'inf'}")
        ax.set_xscale("log")
        ax.set_xticks(list(H_OVER_D))
        ax.set_xticks([], minor=True)
        ax.set_xticklabels([f"{v:g}" for v in H_OVER_D])
        ax.grid(True, alpha=0.3)
    axes[1, 3].axis("off")
    handles, labels = axes[0, 0].get_legend_handles_labels()
    axes[1, 3].legend(handles, labels, loc="center")
    for ax in axes[1]:
        ax.set_xlabel("h/d")
    fig.suptitle("KVLCC2-like tanker (L/B 5.52, B/d 2.79, C_b 0.81): paper's estimate vs direct BEM")
    fig.tight_layout()
    tmp = path.with_name(path.stem + ".tmp.png")
    fig.savefig(tmp, dpi=110)
    plt.close(fig)
    tmp.replace(path)
    return path


if __name__ == "__main__":
    sys.exit(main())
