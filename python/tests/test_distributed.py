"""volcast under mpirun (docs/distributed.md): distribute + DistributedRenderer give one process's
image for 1-4 ranks, from every kind of source; mpi4py can own MPI; a bad file fails every rank
without a hang. Each case runs mpi_script.py under `mpirun --oversubscribe`."""

import gzip
import os
import pathlib
import shutil
import struct
import subprocess
import sys

import numpy as np
import pytest

import volcast

sys.path.insert(0, str(pathlib.Path(__file__).parent))
import mpi_script  # noqa: E402  (the script's volume and modes, for the reference images)

SCRIPT = pathlib.Path(__file__).with_name("mpi_script.py")
# The parts take the single process's samples at its positions; what differs is the regrouped
# compositing's rounding (measured ~1e-6; the C++ DistParts test bounds it by 3e-5).
TOLERANCE = 1e-4

pytestmark = pytest.mark.skipif(
    not volcast.distributed_built() or shutil.which("mpirun") is None,
    reason="this build has no MPI rendering, or there is no mpirun (bash scripts/setup.sh)",
)


def mpirun(ranks, *args, timeout=120):
    env = dict(os.environ)
    if os.geteuid() == 0:  # Open MPI runs as root only when told (CI containers are root)
        env.update(OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    cmd = ["mpirun", "--oversubscribe", "-np", str(ranks), sys.executable, str(SCRIPT), *args]
    return subprocess.run(cmd, env=env, capture_output=True, text=True, timeout=timeout)


def nrrd_bytes(a, encoding):
    data = a.tobytes() if encoding == "raw" else gzip.compress(a.tobytes())
    header = (
        "NRRD0004\ntype: uint8\ndimension: 3\nspace: left-posterior-superior\n"
        f"sizes: {a.shape[2]} {a.shape[1]} {a.shape[0]}\n"
        "space directions: (1,0,0) (0,1.3,0) (0,0,0.8)\nspace origin: (-3.5,2,7.25)\n"
        f"encoding: {encoding}\n\n"
    )
    return header.encode() + data


def sagittal_ras_nrrd_bytes(a):
    """A raw NRRD in RAS space whose index axes run along the loaded volume's y (reversed), z and
    x: the loader permutes and flips them (and RAS into LPS), so the loaded volume is `a`; the
    parts are copied reoriented."""
    stored = np.ascontiguousarray(a[:, ::-1, :].transpose(2, 0, 1))  # [x, z, y reversed]
    ny = a.shape[1]
    header = (
        "NRRD0004\ntype: uint8\ndimension: 3\nspace: right-anterior-superior\n"
        f"sizes: {a.shape[1]} {a.shape[0]} {a.shape[2]}\n"
        "space directions: (0,1.3,0) (0,0,0.8) (-1,0,0)\n"
        f"space origin: (3.5,{-(2 + 1.3 * (ny - 1))},7.25)\nencoding: raw\n\n"
    )
    return header.encode() + stored.tobytes()


def nifti_bytes(a, ras=False):
    """A NIfTI-1 .nii of u8 voxels whose index axes run along L, P, S (sform): it maps in place.
    ras: axes along R, A, S instead, voxels stored reversed in x and y (the loader flips them back,
    so the loaded volume is `a` again; the parts are copied flipped)."""
    if ras:
        a = np.ascontiguousarray(a[:, ::-1, ::-1])
    h = bytearray(352)
    struct.pack_into("<i", h, 0, 348)
    struct.pack_into("<8h", h, 40, 3, a.shape[2], a.shape[1], a.shape[0], 1, 1, 1, 1)
    struct.pack_into("<hh", h, 70, 2, 8)  # datatype uint8, bitpix
    struct.pack_into("<8f", h, 76, 1, 1.0, 1.3, 0.8, 1, 1, 1, 1)
    struct.pack_into("<f", h, 108, 352.0)  # vox_offset
    struct.pack_into("<h", h, 254, 1)  # sform_code
    # RAS rows: x = -i (L), y = -1.3 j (P), z = 0.8 k (S); the origin (-3.5, 2, 7.25) in LPS
    rows = (-1.0, 0, 0, 3.5, 0, -1.3, 0, -2.0, 0, 0, 0.8, 7.25)
    if ras:  # the far corner in x and y is the loaded volume's first voxel
        nx, ny = a.shape[2], a.shape[1]
        rows = (1.0, 0, 0, 3.5 - (nx - 1), 0, 1.3, 0, -2.0 - 1.3 * (ny - 1), 0, 0, 0.8, 7.25)
    struct.pack_into("<12f", h, 280, *rows)
    h[344:348] = b"n+1\0"
    return bytes(h) + a.tobytes()


@pytest.fixture(scope="module")
def seed():
    s = int(os.environ.get("VOLCAST_TEST_SEED", np.random.SeedSequence().entropy % 2**31))
    print(f"test_distributed: VOLCAST_TEST_SEED={s}")
    return s


@pytest.mark.parametrize("ranks", [1, 2, 3, 4])
def test_every_source_gives_one_process_image(ranks, seed, tmp_path):
    a = mpi_script.random_volume(seed)
    nrrd, gz, nii = tmp_path / "v.nrrd", tmp_path / "v_gz.nrrd", tmp_path / "v.nii"
    nrrd.write_bytes(nrrd_bytes(a, "raw"))
    gz.write_bytes(nrrd_bytes(a, "gzip"))
    nii.write_bytes(nifti_bytes(a))
    ras = tmp_path / "v_ras.nii"
    ras.write_bytes(nifti_bytes(a, ras=True))
    sagittal = tmp_path / "v_sagittal_ras.nrrd"
    sagittal.write_bytes(sagittal_ras_nrrd_bytes(a))
    out = tmp_path / "out.npz"
    run = mpirun(ranks, "sources", str(out), str(seed), str(nrrd), str(gz), str(nii), str(ras),
                 str(sagittal))
    assert run.returncode == 0, run.stdout + run.stderr
    got = np.load(out)
    vol = volcast.Volume(a, spacing=(1.0, 1.3, 0.8), origin=(-3.5, 2.0, 7.25))
    for f in (nrrd, nii, ras, sagittal):
        loaded = volcast.load(str(f))
        assert loaded.array.tobytes() == a.tobytes(), f
        assert np.allclose(loaded.spacing, vol.spacing) and np.allclose(loaded.origin, vol.origin)
    renderer = volcast.Renderer("cpu")
    window = (float(a.min()), float(a.max()))
    # their origins are the others' to float rounding
    refs = {"ras-nii": volcast.load(str(ras)), "sagittal-ras-nrrd": volcast.load(str(sagittal))}
    for label in ("every-rank", "root-only", "nrrd", "gz-nrrd", "nii", "ras-nii",
                  "sagittal-ras-nrrd"):
        # raw NRRD (reoriented or not), both .nii and a Volume every rank holds: each rank reads
        # its part; else rank 0 reads the file and sends the parts
        assert bool(got[f"ranged-{label}"]) == (label != "root-only" and label != "gz-nrrd"), label
        ref = refs.get(label, vol)
        for name, cam in mpi_script.cameras_of(ref).items():
            for mode, shading in mpi_script.MODES:
                key = f"{label}/{name}-{mode}-{shading}"
                want = renderer.render(ref, camera=cam, size=(36, 28), mode=mode,
                                       shading=shading, termination=1.0, tf="ct-soft-bone",
                                       window=window).array
                diff = float(np.abs(got[key] - want).max())
                assert diff <= TOLERANCE, f"{key}, {ranks} ranks, seed {seed}: {diff}"
                assert int(got[f"{label}/stats-ranks-{name}-{mode}"]) == ranks
    reading = str(got["reading-gz-nrrd"])
    assert "rank 0 read" in reading and "gzip" in reading, reading


def test_mpi4py_may_own_mpi(tmp_path):
    pytest.importorskip("mpi4py")
    out = tmp_path / "out.npz"
    run = mpirun(2, "mpi4py", str(out))
    assert run.returncode == 0, run.stdout + run.stderr
    assert "finalize" not in (run.stdout + run.stderr).lower(), run.stdout + run.stderr
    assert np.load(out)["image"].shape == (16, 16, 4)


@pytest.mark.parametrize("ranks", [2, 5])
def test_groups_of_ranks_render_side_by_side_on_mpi4py_communicators(ranks, seed, tmp_path):
    pytest.importorskip("mpi4py")
    run = mpirun(ranks, "halves", str(tmp_path / "group"), str(seed))
    assert run.returncode == 0, run.stdout + run.stderr
    renderer = volcast.Renderer("cpu")
    for color in (0, 1):  # the even ranks' volume and the odd ranks'
        members = len(range(color, ranks, 2))
        a = mpi_script.random_volume(seed + color)
        vol = volcast.Volume(a, spacing=(1.0, 1.3, 0.8))
        got = np.load(tmp_path / f"group{color}.npz")
        for name, cam in mpi_script.cameras_of(vol).items():
            for mode, shading in mpi_script.MODES:
                want = renderer.render(vol, camera=cam, size=(36, 28), mode=mode,
                                       shading=shading, termination=1.0, tf="ct-soft-bone",
                                       window=(float(a.min()), float(a.max()))).array
                diff = float(np.abs(got[f"{name}-{mode}-{shading}"] - want).max())
                assert diff <= TOLERANCE, f"group {color}, {name}-{mode}, seed {seed}: {diff}"
                assert int(got[f"stats-ranks-{name}-{mode}"]) == members


def test_a_session_needs_a_communicator_or_nothing():
    with pytest.raises(ValueError, match="mpi4py communicator"):
        volcast.MpiSession(42)


def test_a_missing_file_fails_every_rank_without_a_hang(tmp_path):
    missing = tmp_path / "missing.nrrd"
    run = mpirun(3, "missing", str(tmp_path / "out.npz"), str(missing), timeout=60)
    assert run.returncode != 0
    assert "missing.nrrd" in run.stderr, run.stderr


def test_the_session_without_a_launcher_is_one_rank():
    code = (
        "import volcast\n"
        "s = volcast.MpiSession()\n"
        "t = volcast.MpiSession()\n"  # the same session: a second MPI_Init would fail
        "assert (t.rank, t.size) == (s.rank, s.size)\n"
        "print(s.rank, s.size, s.local_rank, s.local_size)\n"
    )
    env = dict(os.environ)
    run = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True,
                         timeout=60)
    assert run.returncode == 0, run.stderr
    assert run.stdout.split() == ["0", "1", "0", "1"]


def test_camera_orbit_refuses_what_is_not_a_volume():
    # Camera.orbit(DistributedVolume) is the whole volume's camera: every image above uses it.
    with pytest.raises(TypeError):
        volcast.Camera.orbit("not a volume")
