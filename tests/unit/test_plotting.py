"""panelsim.post.plotting on small synthetic datasets: every figure function returns a Figure with
labelled axes, writes PNG and PDF, never touches pyplot; nearest-value selection says what it did.
The wake animation runs on a tiny real snapshot run (`panelsim run --snapshots 8`)."""
import json
import math

import matplotlib
import numpy as np
import pytest
import xarray as xr

matplotlib.use("Agg")

from panelsim.post import plotting  # noqa: E402

from panelsim.study import scaling
from panelsim.study.normalise import normalised_dataset  # noqa: E402

LAW = {"c1": 2.0, "c2": 2.5, "c3": 4.0, "c4": 15.0, "c5": 20.0}
CHORD, RHO, MSTAR = 0.07, 1000.0, 3.86


def _case_row(Li, A, DC, f, N=150, N_step=150):
    """Scalars of one case that follow the scaling laws exactly (as the workflow's fake)."""
    k = scaling.predict_k(Li, DC, A, LAW["c1"], LAW["c2"]) * (1 + 0.5 / N + 0.3 / N_step)
    U = f * CHORD / k
    St = A * k
    CTb = float(scaling.ct_cont(k, LAW["c1"], LAW["c2"]))
    CPb = float(scaling.cp_cont(k, St, LAW["c3"], LAW["c4"], LAW["c5"]))
    Aa = A * CHORD
    m = MSTAR * RHO * CHORD ** 2
    P = CPb * DC * RHO * CHORD * f ** 2 * Aa ** 2 * U
    return {"Li": Li, "A_star": A, "DC": DC, "f": f, "N": N, "N_step": N_step, "U_mean": U,
            "St": St, "k": k, "C_T": CTb * DC, "C_P": CPb * DC, "C_T_burst": CTb,
            "C_P_burst": CPb, "eta": CTb / CPb * (1 + 0.3 * (1 - DC)), "CoT": P / (m * U),
            "status_code": 0, "C_T_net": 1e-5}


def _sweep(Lis=(0.04, 0.08, 0.4), As=(0.3, 0.5, 0.7), DCs=(0.2, 0.5, 0.8), fs=(0.2, 0.6, 1.0)):
    rows = [_case_row(li, a, 1.0, f) for li in Lis for a in As for f in fs]
    rows += [_case_row(li, a, d, 1.0) for li in Lis for a in As for d in DCs]
    rows += [_case_row(0.08, 0.5, 0.5, 1.0, N=n, N_step=s) for n, s in ((76, 150), (300, 150),
                                                                        (150, 75), (150, 300))]
    ids = [f"Li{r['Li']:.3f}_f{r['f']:.2f}_DC{r['DC']:.2f}_A{r['A_star']:.2f}"
           + ("" if (r["N"], r["N_step"]) == (150, 150) else f"_N{r['N']}_S{r['N_step']}")
           for r in rows]
    coords = {"case": ("case", np.array(ids, dtype=object))}
    for k in ("Li", "A_star", "DC", "f", "N", "N_step"):
        coords[k] = ("case", np.array([r[k] for r in rows]))
    coords["chord"] = ("case", np.full(len(rows), CHORD))
    coords["m_star"] = ("case", np.full(len(rows), MSTAR))
    coords["rho"] = ("case", np.full(len(rows), RHO))
    names = [k for k in rows[0] if k not in ("Li", "A_star", "DC", "f", "N", "N_step")]
    data = {k: ("case", np.array([r[k] for r in rows])) for k in names}
    data["case_json"] = ("case", np.array([json.dumps({**r, "chord": CHORD, "rho": RHO})
                                           for r in rows], dtype=object))
    return xr.Dataset(data, coords=coords)


@pytest.fixture(scope="module")
def results():
    sw = _sweep()
    return sw, scaling.scaling_dataset(sw), normalised_dataset(sw)


def _timeseries(DC, Li=0.04, A=0.7, f=1.0, n_cycles=6, N=48):
    """Per-case file layout: a decaying start-up plus a periodic surge; thrust and power bursts."""
    T = 1.0 / (f * DC)
    t = np.linspace(0.0, n_cycles * T, n_cycles * 60 + 1)
    ph = np.mod(t, T) / T
    burst = ph <= DC
    U = 0.25 * (1 - 0.5 * np.exp(-t / (2 * T))) + 0.003 * np.sin(4 * np.pi * ph / DC) * burst
    thrust = np.where(burst, np.sin(4 * np.pi * ph / DC) + 0.3, 0.0)
    power = np.where(burst, 1 + np.cos(4 * np.pi * ph / DC), 0.0)
    case = {"Li": Li, "A_star": A, "DC": DC, "f": f, "chord": CHORD, "rho": RHO, "N": N,
            "N_step": N, "u0_used": 0.1, "delta": 0.06, "thickness": 0.1}
    ds = xr.Dataset(
        {"U": ("time", U), "thrust": ("time", thrust), "power": ("time", power),
         "theta": ("time", 0.3 * np.sin(2 * np.pi * ph / DC) * burst),
         "U_cycle": ("cycle", np.full(n_cycles, U[-1])),
         "U_mean": ((), float(U[-60:].mean())), "status_code": ((), 0), "C_T_net": ((), 1e-5),
         "n_cycles": ((), n_cycles)},
        coords={"time": t, "cycle": np.arange(n_cycles)})
    ds.attrs["case_json"] = json.dumps(case)
    return ds


def _snapshot_ds(DC=0.2, n=8, N=24):
    """A flow file: a few point-vortex pairs per snapshot, snapshot fractions k/n."""
    rng = np.random.default_rng(1)
    f, c = 1.0, CHORD
    T = 1.0 / (f * DC)
    nw = 60
    fr = np.arange(1, n + 1) / n
    wx = np.empty((n, nw))
    wz = np.empty((n, nw))
    wg = np.empty((n, nw))
    x_le = -0.15 * T * fr - 1.0
    for i in range(n):
        wx[i] = x_le[i] + c * rng.uniform(1.0, 15.0, nw)
        wz[i] = c * rng.normal(0.0, 0.7, nw)
        wg[i] = np.where(np.arange(nw) % 2, 1, -1) * 2e-4
    wx[:, -5:] = np.nan
    case = {"Li": 0.08, "A_star": 0.7, "DC": DC, "f": f, "chord": c, "rho": RHO, "N": N,
            "N_step": N, "delta": 0.06, "thickness": 0.1}
    ds = xr.Dataset(
        {"wake_x": (("snapshot", "wake_node"), wx), "wake_z": (("snapshot", "wake_node"), wz),
         "wake_gamma": (("snapshot", "wake_node"), wg), "snapshot_x_le": ("snapshot", x_le),
         "snapshot_theta": ("snapshot", 0.3 * np.sin(2 * np.pi * fr)),
         "snapshot_time": ("snapshot", (10 + fr) * T), "snapshot_fraction": ("snapshot", fr),
         "U_mean": ((), 0.15), "status_code": ((), 0)},
        coords={"cycle": np.arange(10)})
    ds.attrs["case_json"] = json.dumps(case)
    ds.attrs["n_mean_snapshots"] = n
    return ds


def _check(fig, tmp_path, name, n_axes_min=1):
    import matplotlib.pyplot as plt
    assert isinstance(fig, matplotlib.figure.Figure)
    assert plt.get_fignums() == []            # built without pyplot: nothing to show or leak
    axes = [a for a in fig.axes if a.get_label() != "<colorbar>"]
    assert len(axes) >= n_axes_min
    labelled = [a for a in axes if a.axison and a.name != "3d"]
    assert labelled and all(a.get_xlabel() or a.get_ylabel() for a in labelled)
    paths = plotting.save_figure(fig, [tmp_path / f"{name}.png", tmp_path / f"{name}.pdf"], dpi=60)
    for p in paths:
        assert (tmp_path / p.split("/")[-1]).stat().st_size > 3000
    return fig


# ------------------------------------------------------------------------------------------
def test_colours_markers_consistent():
    assert plotting.dc_color(1.0) == (0.0, 0.0, 0.0, 1.0)
    cols = {plotting.dc_color(d) for d in (0.2, 0.4, 0.6, 0.8)}
    assert len(cols) == 4
    assert plotting.dc_color(0.5) == plotting.dc_color(0.5 + 1e-12)
    assert len({plotting.astar_color(a) for a in (0.3, 0.4, 0.5, 0.6, 0.7)}) == 5
    assert [plotting.li_marker(v) for v in (0.04, 0.08, 0.4)] == ["o", "s", "^"]


def test_pick_nearest_and_notes(results):
    sw = results[0]
    ok = np.ones(sw.sizes["case"], bool)
    m, chosen, notes = plotting.pick(sw, ok, Li=0.05, A_star=0.7, DC=0.25)
    assert chosen == {"Li": 0.04, "A_star": 0.7, "DC": 0.2}
    assert any("Li = 0.04 (seed 0.05" in n for n in notes) and any("DC = 0.2" in n for n in notes)
    assert m.sum() >= 1 and np.all(sw["Li"].values[m] == 0.04)
    m, chosen, notes = plotting.pick(sw, ok, Li=0.08, A_star=0.5)
    assert notes == [] and chosen == {"Li": 0.08, "A_star": 0.5}


def test_sweep_figures(results, tmp_path):
    sw, sc, nm = results
    _check(plotting.performance_figure(sw, nm, Li=0.4, A_star=0.7), tmp_path, "performance", 4)
    _check(plotting.ct_cp_unscaled_figure(sw), tmp_path, "Ct_Cp_unscaled", 2)
    _check(plotting.ct_and_cp_figure(sw, sc), tmp_path, "Ct_and_Cp", 3)
    _check(plotting.scaling_vs_simulation_figure(sc), tmp_path, "Scaling_vs_simulation", 3)
    fig = _check(plotting.mechanism_figure(sw, sc, nm), tmp_path, "mechanism", 6)
    # the seed's selections are all present: no substitution note
    assert fig._suptitle is None or "nearest" not in fig._suptitle.get_text()


def test_sweep_figures_note_substitutions(tmp_path):
    sw = _sweep(Lis=(0.08, 0.4), As=(0.5, 0.7), DCs=(0.5, 0.7), fs=(0.6, 1.0))
    sc, nm = scaling.scaling_dataset(sw), normalised_dataset(sw)
    fig = _check(plotting.mechanism_figure(sw, sc, nm), tmp_path, "mechanism_q", 6)
    text = fig._suptitle.get_text()
    assert "nearest available" in text and "0.04" in text
    fig = _check(plotting.performance_figure(sw, nm), tmp_path, "performance_q", 3)
    assert "no data for Li = 0.04" in fig._suptitle.get_text()


def test_time_series_figures(tmp_path):
    runs = [_timeseries(1.0), _timeseries(0.5)]
    fig = _check(plotting.velocity_figure(runs, notes=["a note"]), tmp_path, "velocity", 3)
    assert "a note" in fig._suptitle.get_text()
    _check(plotting.thrust_over_cycle_figure([_timeseries(d) for d in (0.6, 0.8, 1.0)]),
           tmp_path, "thrust_over_cycle", 2)


def test_last_cycle_is_one_period():
    ds = _timeseries(0.5, n_cycles=4)
    x, sel = plotting.last_cycle(ds)
    assert x[0] == pytest.approx(0.0, abs=1e-9) and x[-1] == pytest.approx(1.0, abs=1e-9)
    assert ds.time.values[sel][0] == pytest.approx(3 * 2.0)


def test_discretisation_figure(results, tmp_path):
    sw = results[0]
    v = {k: sw[k].values for k in ("Li", "A_star", "DC", "f")}
    sel = (np.isclose(v["Li"], 0.08) & np.isclose(v["A_star"], 0.5) & np.isclose(v["DC"], 0.5)
           & np.isclose(v["f"], 1.0))
    fig = _check(plotting.discretisation_figure(sw.isel(case=np.nonzero(sel)[0])), tmp_path,
                 "DiscInd", 4)
    texts = [t.get_text() for a in fig.axes for t in a.texts]
    assert any("doubled" in t for t in texts)


def test_snapshot_fractions_and_vorticity(tmp_path):
    ds = _snapshot_ds()
    assert plotting.snapshot_index(ds, 0.25) == 1
    assert plotting.fraction_label(0.05) == "1/20" and plotting.fraction_label(1.0) == "1"
    fld = plotting.vorticity_field(ds, 1, window=(-1, 16, -2.5, 2.5), spacing=0.1)
    om = fld["omega"].values
    assert om.shape == (fld.sizes["z"], fld.sizes["x"]) and np.all(np.isfinite(om))
    assert om.max() > 0 > om.min()                  # both signs of the alternating blobs
    # the window in chords from the leading edge; body outline starts at the LE
    assert fld["x"].values[0] == pytest.approx(-1.0)
    assert np.min(fld["x_body"].values) == pytest.approx(0.0, abs=1e-3)
    fields = [plotting.vorticity_field(ds, plotting.snapshot_index(ds, t), (-1, 16, -2.5, 2.5), 0.1)
              for t in (0.125, 0.25, 0.625, 1.0)]
    fig = _check(plotting.generic_flow_field_figure(fields), tmp_path, "generic", 4)
    assert "1/8" in fig.axes[0].get_title(loc="left")
    sims = [plotting.vorticity_field(_snapshot_ds(DC=d), 0, (-1, 16, -2.5, 2.5), 0.1)
            for d in (0.2, 0.4)]
    _check(plotting.dc_similarity_figure(sims), tmp_path, "similarity", 2)


def test_mean_velocity_field_and_average_jet(tmp_path, monkeypatch):
    from panelsim.post import flowfield
    def fake_velocity(ds, i, gx, gz):        # a steady jet, the same at every snapshot
        x_rel = (gx - float(ds.snapshot_x_le[i])) / CHORD
        return 0.02 * np.exp(-(gz / CHORD) ** 2) * (x_rel > 1), np.zeros_like(gz)

    monkeypatch.setattr(flowfield, "snapshot_velocity", fake_velocity)
    ds = _snapshot_ds(DC=0.2, n=8)
    assert list(plotting.mean_snapshot_indices(ds)) == list(range(8))
    mf = plotting.mean_velocity_field(ds, window=(-1, 12, -2, 2), spacing=0.1)
    u = mf["u_mean"].values
    assert mf.attrs["n_snapshots"] == 8
    assert np.isnan(u).any()                         # the body's swept region is masked
    j = np.argmin(np.abs(mf["x"].values - 5.0))
    i = np.argmin(np.abs(mf["z"].values))
    assert u[i, j] == pytest.approx(0.02)
    cont = _snapshot_ds(DC=1.0, n=8)
    vc = plotting.vorticity_field(cont, 7, (-1, 12, -2, 2), 0.1)
    vi = plotting.vorticity_field(ds, 7, (-1, 12, -2, 2), 0.1)
    mc = plotting.mean_velocity_field(cont, (-1, 12, -2, 2), 0.1)
    fig = _check(plotting.average_jet_figure(vc, vi, mc, mf, notes=["matched"]), tmp_path,
                 "average_jet", 4)
    assert "matched" in fig._suptitle.get_text()
    assert math.isfinite(float(np.nanmax(u)))


# ------------------------------------------------------------------------------------------
# the wake animation (panelsim animate) of a tiny snapshot run
# ------------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def snapshot_run(tmp_path_factory):
    """`panelsim run --snapshots 8` at N = N_step = 32, two cycles (not converged: only the
    file layout matters here)."""
    from panelsim import cli
    path = tmp_path_factory.mktemp("anim") / "case.nc"
    rc = cli.main(["run", "--Li", "0.4", "--A-star", "0.7", "--DC", "0.5", "--f", "1",
                   "--N", "32", "--N-step", "32", "--max-cycles", "2", "--min-cycles", "1", "--snapshots", "8",
                   "--u0", "0.1", "--acceleration", "none", "--merge-spacing", "0",
                   "--near-cutoff", "12", "-o", str(path)])
    assert rc == 0
    return path


def test_run_snapshots_integer_is_evenly_spaced(snapshot_run):
    ds = xr.load_dataset(snapshot_run)
    fr = plotting.snapshot_fractions(ds)
    # each snapshot is taken at the first time step within half a step of k/8; one step is
    # dt / T_cycle = DC / N_step = 0.5 / 32 of the cycle
    assert fr.size == 8
    assert np.all(np.abs(fr - np.arange(1, 9) / 8) <= 0.5 * 0.5 / 32 + 1e-9)


def test_animate_writes_one_gif_frame_per_snapshot(snapshot_run, tmp_path):
    from PIL import Image

    from panelsim import cli
    out = tmp_path / "wake.gif"
    assert cli.main(["animate", str(snapshot_run), "-o", str(out), "--fps", "5"]) == 0
    with Image.open(out) as im:
        assert im.format == "GIF" and im.n_frames == 8
        assert im.size == (960, 540)                      # the default frame size
        assert im.info["duration"] == 200                 # ms at 5 frames per second
        im.seek(0)
        first = np.asarray(im.convert("RGB"), float)
        im.seek(7)
        last = np.asarray(im.convert("RGB"), float)
    # the wake moves and the speed marker travels between frames: not a still picture
    assert np.mean(np.any(first != last, axis=-1)) > 0.01
    assert sorted(p.name for p in tmp_path.iterdir()) == ["wake.gif"]   # no temporary left
    # a subsample at another size
    ds = xr.load_dataset(snapshot_run)
    info = plotting.animate_wake(ds, tmp_path / "small.gif", frames=3, size=(400, 300))
    with Image.open(tmp_path / "small.gif") as im:
        assert im.n_frames == info["n_frames"] == 3 and im.size == (400, 300)


def test_animate_without_snapshots_exits_2_naming_the_file(snapshot_run, tmp_path, capsys):
    from panelsim import cli
    ds = xr.load_dataset(snapshot_run)
    plain = tmp_path / "plain.nc"
    ds.drop_dims(["snapshot", "wake_node", "panel"]).to_netcdf(plain)
    out = tmp_path / "wake.gif"
    assert cli.main(["animate", str(plain), "-o", str(out)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and str(plain) in err and "snapshots" in err
    assert not out.exists()
    assert cli.main(["animate", str(snapshot_run), "-o", str(out), "--frames", "9"]) == 2
    assert "frames" in capsys.readouterr().err and not out.exists()
