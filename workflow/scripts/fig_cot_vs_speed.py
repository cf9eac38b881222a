"""Snakemake script: CoT against the mean speed from a gathered sweep.nc (a generic study).

One line (and colour) per value of ``spec['line']`` (e.g. the phase), a marker per value of
``spec['marker']`` (e.g. h0/c) and a line style per value of ``spec['linestyle']`` (e.g. DC); each
line joins the cases that share its three values, ordered by speed. Cases that did not converge
(status_code != 0) are drawn as open markers and named in a note.
"""
import sys

sys.path.insert(0, snakemake.scriptdir)  # noqa: F821
import _figures  # noqa: E402

log = _figures.setup(snakemake, "fig_cot_vs_speed")  # noqa: F821
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

sm = snakemake  # noqa: F821
spec = dict(sm.params.spec)
ds = _figures.open_ds(sm.input.sweep)

LABELS = {"phase_deg": ("phase", "°"), "heave": ("h0/c", ""), "DC": ("DC", ""),
          "pivot": ("x_p/c", ""), "A_star": ("A*", ""), "Li": ("Li", ""), "f": ("f", " Hz"),
          "pitch_deg": ("θ0", "°"), "section": ("section", "")}
MARKERS = ["o", "s", "^", "D", "v", "P"]
STYLES = ["-", "--", ":", "-."]


def values(name):
    """The input's value per case. The names were checked before any job (the config schema
    allows the sweep keys only); a gait key sweep.nc lacks is at the seed's value in every case
    (gather writes the gait coordinates only when some case leaves the seed's gait)."""
    if name in ds.coords or name in ds:
        arr = np.asarray(ds[name].values)
    else:
        from panelsim.params import GAIT_FIELDS
        arr = np.array([GAIT_FIELDS[name]] * ds.sizes["case"])
    if arr.dtype.kind == "f" and np.isnan(arr).any():   # pitch_deg None: theta0 from A*
        arr = np.array(["from A*" if np.isnan(v) else f"{v:g}" for v in arr], dtype=object)
    elif arr.dtype == object and any(v is None for v in arr):
        arr = np.array(["from A*" if v is None else v for v in arr], dtype=object)
    return arr


def text(name, v):
    label, unit = LABELS.get(name, (name, ""))
    return f"{label} = {v:g}{unit}" if isinstance(v, (int, float, np.number)) else f"{label} = {v}"


line, marker, style = values(spec["line"]), values(spec["marker"]), values(spec["linestyle"])
x, cot = np.asarray(ds[spec["x"]].values, float), np.asarray(ds["CoT"].values, float)
ok = np.asarray(ds["status_code"].values) == 0 if "status_code" in ds else np.ones(len(x), bool)
L, M, S = (list(dict.fromkeys(sorted(a.tolist()))) for a in (line, marker, style))
S = S[::-1]                     # DC = 1 first: solid
colors = plt.get_cmap("viridis")(np.linspace(0.0, 0.85, max(len(L), 1)))

fig, ax = plt.subplots(figsize=(6.4, 4.6), constrained_layout=True)
for i, lv in enumerate(L):
    for j, mv in enumerate(M):
        for k, sv in enumerate(S):
            sel = (line == lv) & (marker == mv) & (style == sv) & np.isfinite(x) & np.isfinite(cot)
            if not sel.any():
                continue
            order = np.argsort(x[sel])
            xs, ys, oks = x[sel][order], cot[sel][order], ok[sel][order]
            ax.scatter(xs[oks], ys[oks], color=colors[i], marker=MARKERS[j % len(MARKERS)], s=36,
                       zorder=3)
            ax.scatter(xs[~oks], ys[~oks], facecolor="none", edgecolor=colors[i],
                       marker=MARKERS[j % len(MARKERS)], s=36, zorder=3)
# lines between the cases of one value of `line`, across the marker values (the phase's curve)
for i, lv in enumerate(L):
    for k, sv in enumerate(S):
        sel = (line == lv) & (style == sv) & np.isfinite(x) & np.isfinite(cot)
        if sel.sum() > 1:
            order = np.argsort(x[sel])
            ax.plot(x[sel][order], cot[sel][order], color=colors[i], ls=STYLES[k % len(STYLES)],
                    lw=1.2)
handles = [plt.Line2D([], [], color=colors[i], lw=2, label=text(spec["line"], v))
           for i, v in enumerate(L)]
handles += [plt.Line2D([], [], color="0.3", ls="none", marker=MARKERS[j % len(MARKERS)],
                       label=text(spec["marker"], v)) for j, v in enumerate(M)]
handles += [plt.Line2D([], [], color="0.3", ls=STYLES[k % len(STYLES)],
                       label=text(spec["linestyle"], v)) for k, v in enumerate(S)]
ax.legend(handles=handles, fontsize=8, frameon=False, ncol=1, loc="best")
ax.set_xlabel("mean speed Ū (m/s)" if spec["x"] == "U_mean" else spec["x"])
ax.set_ylabel("cost of transport CoT (J kg⁻¹ m⁻¹)")
if spec.get("title"):
    ax.set_title(spec["title"], fontsize=10)
bad = [str(c) for c, o in zip(ds["case"].values, ok) if not o]
if bad:
    fig.text(0.01, 0.99, "open markers: not converged: " + ", ".join(bad), fontsize=6,
             va="top")
_figures.save(fig, [sm.output.png, sm.output.pdf], sm.params.dpi, log)
