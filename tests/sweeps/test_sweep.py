"""`pittedgear sweep` end to end: a small sweep (8 cases x 0.2 s) on a local cluster of two
processes, on the FMI 2.0 archive (a doStep per sample) and on the FMI 3.0 archive (blocks),
and through `--scheduler` on a real `dask scheduler` with two `dask worker` processes on
127.0.0.1, each stored signal compared bit for bit with a direct single run of the FMI 2.0
archive; labels and parameters; resume by content hash without re-reading unchanged samples; a
worker killed mid-sweep; cases that fail in the FMU; bad specs refused before any run."""

from __future__ import annotations

import math
import os
import re
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
import zarr
from pittedgear import PITTING_LEVELS
from pittedgear.runner import Record
from pittedgear.process_cluster import ProcessCluster
from pittedgear.spectra import add_noise, features, line_amplitudes
from pittedgear.sweep import ChunkEncoder, _glibc, signal_codec, write_file

CUSTOM = "1.9, 10, 0.3, 0.2, 0.4; 2.3, 4, 0.2, 0.2, 0.3"
SMALL = """\
fmu = "{fmu}"
duration = 0.2
transient = 0.1
sample_rate = 51200
outputs = ["sensor.a_y", "mesh.force"]
seed = 7

[factors]
level = ["healthy", "slight", "severe"]
speed_rpm = [1800]
torque = [20.0]
snr_db = [inf, 20]

[[factors.custom]]
name = "two pits"
pits = "{custom}"
"""
# For the killed worker: cases long enough that one is surely running when the kill comes.
LONG = """\
fmu = "{fmu}"
duration = 1.0
transient = 0.5
outputs = ["sensor.a_y"]

[factors]
level = ["healthy", "slight", "moderate", "severe"]
speed_rpm = [1800, 2400]
"""


def write_spec(path: Path, template: str, fmu: Path) -> Path:
    path.write_text(template.format(fmu=fmu, custom=CUSTOM))
    return path


def sweep(*args, check=True, timeout=600) -> subprocess.CompletedProcess:
    r = subprocess.run([sys.executable, "-m", "pittedgear", "sweep", *map(str, args)], capture_output=True,
                       text=True, timeout=timeout)
    if check:
        assert r.returncode == 0, f"pittedgear sweep {args} failed ({r.returncode}):\n{r.stdout}\n{r.stderr}"
    return r


def expected_values(ds, i: int) -> dict:
    """The FMU start values a case's labels stand for, rebuilt from the labels alone."""
    level, rpm, torque = str(ds.level.values[i]), float(ds.speed_rpm.values[i]), float(ds.torque.values[i])
    values = {"pitting.custom": str(ds.custom_pits.values[i])} if level == "custom" else {
        "pitting.level": PITTING_LEVELS[level]}
    values.update({"pinion.w_start": rpm * 2 * math.pi / 60, "pinion.tau": torque, "gear.tau": -torque * 47 / 18})
    return values


def assert_equal_to_direct_runs(store: Path, direct, outputs: list[str]):
    ds = xr.open_zarr(store)
    assert (ds.status.values == 1).all(), ds.error.values
    record = Record(float(ds.attrs["spec"]["sample_rate"]), float(ds.attrs["spec"]["transient"]),
                    float(ds.attrs["spec"]["duration"]))
    assert np.array_equal(ds.time.values, record.times())
    for i in range(ds.sizes["case"]):
        clean, _ = direct.run(expected_values(ds, i), record, outputs)
        snr, seed = float(ds.snr_db.values[i]), int(ds.noise_seed.values[i])
        for k, name in enumerate(outputs):
            want = add_noise(clean[name], snr, seed + k)
            got = ds[name].values[i]
            assert got.dtype == np.float64 and np.array_equal(got, want), (i, name)
        if math.isfinite(snr):  # the noise is there, at the SNR asked for
            noise = ds["sensor.a_y"].values[i] - clean["sensor.a_y"]
            ratio = np.std(noise) / np.std(clean["sensor.a_y"])
            assert ratio == pytest.approx(10 ** (-snr / 20), rel=0.05), (i, ratio)
        f = features(ds["sensor.a_y"].values[i], record.sample_rate, 18 * ds.speed_rpm.values[i] / 60,
                     ds.speed_rpm.values[i] / 60)
        assert np.array_equal(ds.sideband.values[i], f["sideband"]) and ds.rms.values[i] == f["rms"]
    return ds


@pytest.fixture(scope="module")
def local_store(fmu_file, tmp_path_factory):
    d = tmp_path_factory.mktemp("local")
    spec = write_spec(d / "small.toml", SMALL, fmu_file)
    r = sweep(spec, "--out", d / "data.zarr", "--workers", 2)
    return spec, d / "data.zarr", r


def test_local_cluster_stores_what_a_direct_run_gives(local_store, direct):
    spec, store, r = local_store
    assert "8 cases, 0 already done, 8 run, 0 failed" in r.stdout and "on 2 workers" in r.stdout, r.stdout
    assert "8/8" in r.stderr and "case/s" in r.stderr, r.stderr  # the progress bar, with its rate and ETA
    # The once-per-sweep costs are parts of the total, each measured (not 0) and together less.
    m = re.search(r"in ([\d.]+) s on 2 workers \(start-up ([\d.]+) s, teardown ([\d.]+) s;", r.stdout)
    assert m, r.stdout
    total, startup, teardown = map(float, m.groups())
    assert startup > 0 and teardown > 0 and startup + teardown < total, r.stdout
    ds = assert_equal_to_direct_runs(store, direct, ["sensor.a_y", "mesh.force"])
    assert len(set(ds.worker.values)) == 2  # both processes ran cases


@pytest.fixture(scope="module")
def block_store(fmu3_file, tmp_path_factory):
    d = tmp_path_factory.mktemp("blocks")
    spec = write_spec(d / "small.toml", SMALL, fmu3_file)
    r = sweep(spec, "--out", d / "data.zarr", "--workers", 2, "--no-progress")
    return spec, d / "data.zarr", r


def test_the_fmi3_archive_stores_the_same_samples_in_blocks(block_store, local_store, direct):
    _, store, r = block_store
    assert "8 cases, 0 already done, 8 run, 0 failed" in r.stdout, r.stdout
    ds = assert_equal_to_direct_runs(store, direct, ["sensor.a_y", "mesh.force"])
    assert ds.attrs["fmi_version"] == "3.0" and ds.attrs["runner"] == "blocks" and ds.attrs["block_length"] > 1
    ref = xr.open_zarr(local_store[1])
    assert ref.attrs["fmi_version"] == "2.0" and ref.attrs["runner"] == "per sample"
    for name in ("sensor.a_y", "mesh.force", "sideband", "mesh_harmonic", "rms", "kurtosis", "noise_seed",
                 "chunk_sha256"):
        assert np.array_equal(ds[name].values, ref[name].values), name
    # the same records, but another FMU file: other content hashes
    assert not set(ds.case_hash.values) & set(ref.case_hash.values)


def test_a_spec_without_fmu_takes_the_fmi3_archive(fmu_file, fmu3_file, tmp_path, monkeypatch):
    from pittedgear.spec import default_fmu, load

    fmus = tmp_path / "target" / "fmu"
    fmus.mkdir(parents=True)
    (fmus / fmu_file.name).symlink_to(fmu_file)
    monkeypatch.delenv("PGP_FMU", raising=False)
    monkeypatch.chdir(fmus)
    assert default_fmu() == fmus / "PittedGearPair.fmu"  # the FMI 2.0 archive alone
    (fmus / "PittedGearPair-fmi3.fmu").symlink_to(fmu3_file)
    spec = tmp_path / "s.toml"
    spec.write_text("duration = 0.1\n")
    assert load(spec).fmu == fmus / "PittedGearPair-fmi3.fmu"


def test_an_output_without_block_array_is_refused_on_the_fmi3_archive(fmu3_file, tmp_path):
    from pittedgear.spec import SpecError, load
    from pittedgear.sweep import prepare

    path = tmp_path / "bad.toml"
    path.write_text(f'fmu = "{fmu3_file}"\nduration = 0.1\noutputs = ["sensor.a_y", "gear.w"]\n')
    with pytest.raises(SpecError) as e:
        prepare(load(path))
    assert e.value.problems == [("outputs", 3, e.value.problems[0][2])]
    assert "'gear.w' has no block array in the FMI 3.0 archive" in e.value.problems[0][2]


def test_labels_parameters_and_provenance(local_store, fmu_file):
    spec, store, _ = local_store
    ds = xr.open_zarr(store)
    assert ds.sizes == {"case": 8, "time": 10240, "line": 15, "harmonic": 10}
    assert list(ds.level.values) == ["healthy"] * 2 + ["slight"] * 2 + ["severe"] * 2 + ["custom"] * 2
    assert list(ds.layout.values)[-2:] == ["two pits"] * 2 and list(ds.custom_pits.values)[-1] == CUSTOM
    assert list(ds.snr_db.values) == [math.inf, 20.0] * 4
    assert np.isnan(ds.pit_u.values[0]) and ds.pit_u.values[2] == pytest.approx(1.9)  # the FMU's default
    assert ds.pit_depth.values[5] == pytest.approx(0.4) and np.isnan(ds.pit_a.values[7])
    assert (ds.speed_rpm.values == 1800).all() and (ds.torque.values == 20).all()
    assert len(set(ds.noise_seed.values)) == 8 and len(set(ds.case_hash.values)) == 8
    for name in ("level", "snr_db", "case_hash"):
        assert name in ds["sensor.a_y"].coords  # labels are coordinates of the signals
    # f_m = 540 Hz at 1800 rpm; its line grows from healthy to severe at no noise
    assert ds.sideband_hz.values[0, 2] == 540.0 and str(ds.line.values[2]) == "f_m"
    first = ds.sideband.values[:, [1, 3]].sum(axis=1)
    assert first[4] > 3 * first[0]  # severe's ±1·f1 sidebands over healthy's
    assert (ds.kurtosis.values > 1).all() and (ds.rms.values > 0).all()
    import hashlib

    assert ds.attrs["fmu_sha256"] == hashlib.sha256(fmu_file.read_bytes()).hexdigest()
    assert ds.attrs["fmu_version"] and ds.attrs["spec_toml"] == spec.read_text()
    assert {"pittedgear", "fmpy", "dask", "zarr"} <= set(ds.attrs["packages"])


def test_resume_skips_by_content_hash(local_store, tmp_path):
    spec, store, _ = local_store
    r = sweep(spec, "--out", store, "--workers", 2, "--no-progress")
    assert "8 already done, 0 run" in r.stdout, r.stdout
    # One sample of one case changed behind the sweep's back: the case no longer matches its
    # hash, so it alone runs again and the store is restored.
    g = zarr.open_group(str(store), mode="r+")
    good = g["sensor.a_y"][3, :]
    g["sensor.a_y"][3, 100] = good[100] + 1.0
    r = sweep(spec, "--out", store, "--workers", 2, "--no-progress")
    assert "7 already done, 1 run, 0 failed" in r.stdout, r.stdout
    assert np.array_equal(zarr.open_group(str(store))["sensor.a_y"][3, :], good)
    # Another sweep into the same store is refused, and the store is left alone.
    other = tmp_path / "other.toml"
    other.write_text(spec.read_text().replace("seed = 7", "seed = 8"))
    r = sweep(other, "--out", store, "--no-progress", check=False)
    assert r.returncode == 2 and "holds another sweep" in r.stderr, r.stderr
    assert np.array_equal(zarr.open_group(str(store))["sensor.a_y"][3, :], good)


@pytest.fixture(scope="module")
def cluster(tmp_path_factory):
    with ProcessCluster(2, tmp_path_factory.mktemp("dask")) as c:
        assert c.address.startswith("tcp://127.0.0.1:"), c.address
        yield c


def test_scheduler_gives_the_same_store(local_store, cluster, direct, tmp_path):
    spec, local, _ = local_store
    r = sweep(spec, "--out", tmp_path / "remote.zarr", "--scheduler", cluster.address, "--no-progress")
    assert "8 run, 0 failed" in r.stdout and "on 2 workers" in r.stdout, r.stdout
    ds = assert_equal_to_direct_runs(tmp_path / "remote.zarr", direct, ["sensor.a_y", "mesh.force"])
    ref = xr.open_zarr(local)
    for name in ("sensor.a_y", "mesh.force", "sideband", "mesh_harmonic", "case_hash", "noise_seed"):
        assert np.array_equal(ds[name].values, ref[name].values), name
    assert all(w.startswith("tcp://127.0.0.1:") for w in ds.worker.values)
    # The cluster outlives the sweep; its workers no longer hold the FMU.
    from distributed import Client
    from pittedgear.sweep import PLUGIN

    with Client(cluster.address, timeout="30s") as c:
        held = c.run(lambda dask_worker: PLUGIN in dask_worker.plugins)
    assert len(held) == 2 and not any(held.values()), held


def test_a_killed_worker_costs_only_its_batch(cluster, direct, fmu_file, tmp_path):
    """Two cases per task: the batch the killed worker was running reruns on the other."""
    out = kill_a_worker_mid_sweep(cluster, direct, fmu_file, tmp_path)
    assert "run again one at a time" not in out, out  # Dask reran the batch itself


def test_a_batch_whose_worker_dies_is_rerun_one_case_at_a_time(direct, fmu_file, tmp_path):
    """A scheduler that gives up on a task at its worker's first death (allowed-failures = 0)
    hands the sweep a KilledWorker for the batch the worker was running: the sweep reruns its
    cases one by one (so that a case that kills its worker every time fails alone), and the
    dataset ends complete."""
    with ProcessCluster(2, tmp_path, scheduler_env={"DASK_DISTRIBUTED__SCHEDULER__ALLOWED_FAILURES": "0"}) as c:
        out = kill_a_worker_mid_sweep(c, direct, fmu_file, tmp_path)
    assert "a batch of 2 cases failed (KilledWorker" in out and "run again one at a time" in out, out


def kill_a_worker_mid_sweep(cluster, direct, fmu_file, tmp_path) -> str:
    """Runs the LONG sweep on `cluster`, two cases per task, and kills a worker once a case is
    stored; checks that the sweep still stores every case as a direct run gives it and that
    the nanny replaces the worker. Returns what the command printed."""
    spec = write_spec(tmp_path / "long.toml", LONG, fmu_file)
    store = tmp_path / "killed.zarr"
    before = cluster.worker_processes()
    assert len(before) == 2, before
    proc = subprocess.Popen([sys.executable, "-m", "pittedgear", "sweep", spec, "--out", store, "--scheduler",
                             cluster.address, "--no-progress", "--cases-per-task", "2"], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True)
    # Once a first batch is in the store, both workers are busy with the next ones: kill one.
    deadline = time.monotonic() + 300
    while True:
        assert proc.poll() is None, proc.communicate()
        assert time.monotonic() < deadline, "no case finished"
        try:
            if (zarr.open_group(str(store), mode="r")["status"][...] == 1).sum() >= 1:
                break
        except Exception:
            pass  # the store is being created
        time.sleep(0.02)
    victim = before[0]
    victim.kill()
    victim.wait(timeout=30)
    out, err = proc.communicate(timeout=600)
    assert proc.returncode == 0, f"{out}\n{err}"
    assert "8 cases, 0 already done, 8 run, 0 failed" in out, out
    assert_equal_to_direct_runs(store, direct, ["sensor.a_y"])
    # the nanny replaced the killed process
    assert not victim.is_running()
    deadline = time.monotonic() + 60
    while len(cluster.worker_processes()) < 2 and time.monotonic() < deadline:
        time.sleep(0.2)
    assert len(cluster.worker_processes()) == 2
    return out + err


@pytest.mark.parametrize("archive, per_task", [("fmi2", 1), ("fmi3", 1), ("fmi3", 3)])
def test_a_failing_case_is_recorded_and_the_sweep_goes_on(archive, per_task, fmu_file, fmu3_file, tmp_path):
    """A case the FMU fails at run time, through the command and the workers as any case: a
    torque of 1e9 N.m passes the spec check (the FMU initializes with it) but runs the pinion
    away, and the first doStep refuses to exceed its work budget. In a batch of three, its
    neighbours run as they would alone."""
    fmu = fmu3_file if archive == "fmi3" else fmu_file
    spec_path = tmp_path / "fails.toml"
    spec_path.write_text(f'fmu = "{fmu}"\nduration = 0.05\n[factors]\nlevel = ["slight"]\n'
                         'torque = [20.0, 1e9, 25.0]\n')
    r = sweep(spec_path, "--out", tmp_path / "f.zarr", "--workers", 1, "--no-progress", "--cases-per-task",
              per_task, check=False)
    assert r.returncode == 1, (r.stdout, r.stderr)
    assert "3 cases, 0 already done, 2 run, 1 failed" in r.stdout, r.stdout
    assert "case 1: CaseError:" in r.stderr and "needs more integrator steps than its budget" in r.stderr, r.stderr
    ds = xr.open_zarr(tmp_path / "f.zarr")
    assert list(ds.status.values) == [1, 2, 1]
    assert "needs more integrator steps than its budget" in str(ds.error.values[1]), ds.error.values
    assert np.isnan(ds["sensor.a_y"].values[1]).all()
    assert np.isfinite(ds["sensor.a_y"].values[[0, 2]]).all()  # the case after it ran on the same worker
    # a resume runs the failed case again (it fails again), and only it
    r = sweep(spec_path, "--out", tmp_path / "f.zarr", "--workers", 1, "--no-progress", check=False)
    assert r.returncode == 1 and "2 already done, 0 run, 1 failed" in r.stdout, r.stdout


def test_resume_reads_no_samples_of_unchanged_cases(local_store, tmp_path, monkeypatch):
    """A resume stats the chunk files of each stored case (O(cases) metadata) and hashes the
    chunk files only of a case whose files changed since they were written; a copied store is
    hashed once, then trusted again; --verify hashes everything."""
    import shutil

    import pittedgear.sweep as sweep_module
    from pittedgear.spec import load
    from pittedgear.sweep import prepare

    spec_path, store, _ = local_store
    copy = tmp_path / "copy.zarr"
    shutil.copytree(store, copy)
    spec = load(spec_path)
    _, case_list, _, _ = prepare(spec)
    hashed = []
    real_digest = sweep_module.chunk_digest
    monkeypatch.setattr(sweep_module, "chunk_digest", lambda parts: hashed.append(1) or real_digest(parts))

    def resume(**kw):
        hashed.clear()
        _, done = sweep_module._open_for_resume(copy, case_list, spec, **kw)
        return int(done.sum()), len(hashed)

    assert resume() == (8, 8)  # a copy: new inodes and times, every case hashed and found intact
    assert resume() == (8, 0)  # its fingerprints renewed: no sample read
    assert resume(verify=True) == (8, 8)
    g = zarr.open_group(str(copy), mode="r+")
    g["mesh.force"][5, 7] = 0.0  # behind the sweep's back
    assert resume() == (7, 1)
    assert resume() == (7, 1)  # still changed, still not done


BAD_SPECS = [
    # (what, spec body after the fmu line, key, line, message part)
    ("unknown key", "duration = 0.1\nsample_rat = 51200\n", "sample_rat", 3, "unknown key"),
    ("unknown factor", "duration = 0.1\n[factors]\nlevel = [\"slight\"]\nspeed = [1800]\n", "factors.speed", 5,
     "unknown key"),
    ("unknown level", "duration = 0.1\n\n[factors]\nlevel = [\"healthy\", \"awful\"]\n", "factors.level", 5,
     "unknown level 'awful'"),
    ("inverted range", "duration = 0.1\n[factors]\nlevel = [\"slight\"]\n[factors.pits]\n"
     "u = {min = 2.1, max = 1.7, steps = 3}\n", "factors.pits.u", 6, "empty or inverted range"),
    ("empty list", "duration = 0.1\n[factors]\nspeed_rpm = []\n", "factors.speed_rpm", 4, "empty list"),
    ("misfit layout", "duration = 0.1\n[factors]\nlevel = []\n\n[[factors.custom]]\nname = \"ok\"\n"
     "pits = \"1.9, 10, 0.3, 0.2, 0.4\"\n[[factors.custom]]\nname = \"deep\"\npits = \"1.9, 10, 0.3, 0.2, 9\"\n",
     "factors.custom.pits", 11, "layout 'deep' does not fit the tooth"),
    ("misfit preset range", "duration = 0.1\n[factors]\nlevel = [\"severe\"]\n[factors.pits]\n"
     "b = [0.2, 3.0]\n", "factors.pits.b", 6, "do not fit the tooth"),
    # Neither the all-smallest nor the all-largest pit leaves the active flank; the low centre
    # with the tall pit does.
    ("misfit mixed corner", "duration = 0.1\n[factors]\nlevel = [\"slight\"]\n[factors.pits]\n"
     "u = [0.3, 1.0, 2.0]\nb = [0.1, 0.5]\n", "factors.pits.b", 7, "b = 0.5 mm, u = 0.3 mm do not fit the tooth"),
    ("unknown output", "duration = 0.1\noutputs = [\"sensor.a_z\"]\n", "outputs", 3, "not a Real output"),
]


@pytest.mark.parametrize("what,body,key,line,message", BAD_SPECS, ids=[b[0] for b in BAD_SPECS])
def test_a_bad_spec_is_refused_naming_key_and_line(what, body, key, line, message, fmu_file, tmp_path):
    from pittedgear.spec import SpecError, load
    from pittedgear.sweep import prepare

    path = tmp_path / "bad.toml"
    path.write_text(f'fmu = "{fmu_file}"\n' + body)
    with pytest.raises(SpecError) as e:
        prepare(load(path))
    assert any(k == key and n == line and message in m for k, n, m in e.value.problems), e.value.problems
    assert f"bad.toml:{line}: `{key}`" in str(e.value)


def test_the_command_refuses_a_bad_spec_before_any_run(fmu_file, tmp_path):
    path = tmp_path / "bad.toml"
    path.write_text(f'fmu = "{fmu_file}"\nduration = 0.1\n[factors]\nlevel = ["severe", "rusty"]\n')
    r = sweep(path, "--out", tmp_path / "never.zarr", check=False)
    assert r.returncode == 2, (r.stdout, r.stderr)
    assert "bad.toml:4: `factors.level`: unknown level 'rusty'" in r.stderr, r.stderr
    assert not (tmp_path / "never.zarr").exists()


@pytest.mark.parametrize("samples, chunk", [(2500, 1000), (3000, 3000)])
def test_the_workers_chunk_bytes_are_zarrs(samples, chunk, tmp_path):
    """The workers encode the signals into chunk files themselves: byte for byte what zarr
    writes for the same samples, an edge chunk padded as zarr pads it, and read back by zarr."""
    root = zarr.open_group(str(tmp_path / "z.zarr"), mode="w", zarr_format=3)
    a = root.create_array("s", shape=(2, samples), dtype=np.float64, chunks=(1, chunk), fill_value=math.nan,
                          compressors=signal_codec())
    x = np.cumsum(np.random.default_rng(7).standard_normal(samples))
    a[0, :] = x
    encode = a.metadata.chunk_key_encoding.encode_chunk_key
    ours = ChunkEncoder.of(a).encode(x)
    assert len(ours) == -(-samples // chunk)
    for j, data in enumerate(ours):
        assert data == (tmp_path / "z.zarr" / "s" / encode((0, j))).read_bytes(), j
        write_file(tmp_path / "z.zarr" / "s" / encode((1, j)), data)
    assert np.array_equal(a[1, :], x)


@pytest.mark.parametrize("n", [51200, 51163])
def test_line_amplitudes_are_the_dft_at_each_line(n):
    """On a bin the FFT's, off a bin (a record of no whole number of periods) the DFT at the
    line itself, computed in blocks: both equal the direct sum."""
    fs = 51200.0
    j = np.arange(n)
    x = 0.7 * np.sin(2 * np.pi * 437.3 * j / fs) + 1e-3 * np.random.default_rng(3).standard_normal(n) + 5.0
    hz = np.array([437.3, 1000.7, 12.34, 100.0, 475.0, 25_000.5])
    got = line_amplitudes(x, fs, hz)
    d = x - x.mean()
    direct = np.array([2 * np.abs(np.dot(d, np.exp(-2j * np.pi * f * j / fs))) / n for f in hz])
    np.testing.assert_allclose(got, direct, rtol=1e-9, atol=1e-13)
    assert abs(got[0] - 0.7) < 0.02  # the sine's amplitude, leaking a little off its bin


@pytest.mark.parametrize("rpm", [1500, 1800, 2100, 2400, 1777])
def test_lines_of_whole_revolutions_are_the_full_ffts_bins(rpm):
    """A gear's lines on a record of whole revolutions are every R-th bin (R revolutions), read
    from the FFT of the record folded onto itself: they equal the full FFT's bins. 1777 rpm is
    no whole number of revolutions in a second: the lines are off the bins, taken as DFTs."""
    fs, n = 51200.0, 51200
    f1 = rpm / 60
    j = np.arange(n)
    x = (np.sin(2 * np.pi * 18 * f1 * j / fs) + 0.1 * np.sin(2 * np.pi * 17 * f1 * j / fs)
         + 1e-2 * np.random.default_rng(5).standard_normal(n))
    f = features(x, fs, 18 * f1, f1)
    hz = np.concatenate([f["sideband_hz"], 18 * f1 * np.arange(1, f["mesh_harmonic"].size + 1)])
    d = x - x.mean()
    if (n * f1 / fs).is_integer():
        full = 2 * np.abs(np.fft.rfft(d))[np.round(hz * n / fs).astype(int)] / n
    else:
        full = np.array([2 * np.abs(np.dot(d, np.exp(-2j * np.pi * h * j / fs))) / n for h in hz])
    np.testing.assert_allclose(np.concatenate([f["sideband"], f["mesh_harmonic"]]), full, rtol=1e-9, atol=1e-13)
    assert f["rms"] == pytest.approx(np.std(x), rel=1e-12)
    assert f["kurtosis"] == pytest.approx(np.mean(d**4) / np.mean(d**2) ** 2, rel=1e-12)


def test_batches_shrink_to_single_cases_at_the_end():
    from pittedgear.sweep import MAX_CASES_PER_TASK, batch_sizes

    for cases, workers in [(64, 1), (64, 2), (1000, 2), (7, 4), (1, 1)]:
        sizes = batch_sizes(cases, workers)
        assert sum(sizes) == cases and all(1 <= s <= MAX_CASES_PER_TASK for s in sizes), (cases, workers, sizes)
        assert sizes == sorted(sizes, reverse=True), sizes
        assert sizes[-min(cases, workers):] == [1] * min(cases, workers), sizes
    assert batch_sizes(64, 2)[0] == MAX_CASES_PER_TASK
    assert batch_sizes(7, 2, cases_per_task=3) == [3, 3, 1]


@pytest.mark.skipif(_glibc() is None, reason="glibc's malloc thresholds")
def test_a_worker_keeps_the_memory_a_case_frees():
    """Under the trim threshold Dask's nanny sets, every 400 kB array is mapped afresh and its
    pages faulted in again; with `keep_freed_memory` the next array reuses them, and with
    keep=False a worker goes back to giving memory back."""
    script = """
import resource, numpy as np
from pittedgear.sweep import keep_freed_memory

def faults():
    before = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
    for _ in range(50):
        x = np.ones(51200)
        del x
    return resource.getrusage(resource.RUSAGE_SELF).ru_minflt - before

faults()
print(faults(), keep_freed_memory(), faults(), faults(), keep_freed_memory(False), faults())
"""
    env = dict(os.environ, MALLOC_TRIM_THRESHOLD_="65536")
    r = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True, env=env, timeout=60)
    assert r.returncode == 0, r.stderr
    trimmed, kept_ok, _, kept, restored_ok, restored = r.stdout.split()
    # 50 arrays of 100 pages each: nearly all faulted in anew, then nearly none.
    assert kept_ok == "True" and restored_ok == "True", r.stdout
    assert int(trimmed) > 50 * 80 and int(kept) < 50 * 5 and int(restored) > 50 * 80, r.stdout
