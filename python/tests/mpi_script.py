"""Run by test_distributed.py under mpirun: volcast.distribute and DistributedRenderer on every
rank, the composited images saved by rank 0 for the test to compare with one process's.

    mpirun -np N python3 mpi_script.py CASE OUT.npz [ARGS...]
"""

import sys

import numpy as np

import volcast

MODES = (("dvr", True), ("dvr", False), ("mip", False), ("iso", True))


def random_volume(seed):
    """Smoothed noise, (z, y, x) u8, the same on every rank (the seed is the test's)."""
    rng = np.random.default_rng(seed)
    a = rng.random((21, 17, 19))
    for axis in range(3):  # a few box filters: structure at several scales, not white noise
        a = (a + np.roll(a, 1, axis) + np.roll(a, -1, axis)) / 3
    a = (a - a.min()) / (a.max() - a.min())
    return np.ascontiguousarray(a * 255, dtype=np.uint8)


def render_all(mpi, dvol, cameras):
    """Every mode from every camera; rank 0 gets the images."""
    r = volcast.DistributedRenderer(mpi, "cpu")
    images = {}
    for name, cam in cameras.items():
        for mode, shading in MODES:
            img = r.render(dvol, camera=cam, size=(36, 28), mode=mode, shading=shading,
                           termination=1.0, tf="ct-soft-bone")
            assert (img is None) == (mpi.rank != 0)
            if img is not None:
                images[f"{name}-{mode}-{shading}"] = img.array
                images[f"stats-ranks-{name}-{mode}"] = np.array(img.stats["ranks"])
    return images


def cameras_of(dvol):
    return {
        "outside": volcast.Camera.orbit(dvol, 35, 25),
        "inside": volcast.Camera.orbit(dvol, 10, 5, 0.1),
        "ortho": volcast.Camera.orbit(dvol, 120, -30, orthographic=True),
    }


def case_sources(mpi, out, seed, nrrd, gz_nrrd, nii, ras_nii, sagittal_nrrd):
    """One volume seven ways: held by every rank, held by rank 0 only, read from five files."""
    a = random_volume(int(seed))
    vol = volcast.Volume(a, spacing=(1.0, 1.3, 0.8), origin=(-3.5, 2.0, 7.25))
    results = {}
    sources = {
        "every-rank": lambda: volcast.distribute(mpi, vol),
        "root-only": lambda: volcast.distribute(mpi, vol if mpi.rank == 0 else None,
                                                root_only=True),
        "nrrd": lambda: volcast.distribute(mpi, nrrd),
        "gz-nrrd": lambda: volcast.distribute(mpi, gz_nrrd),
        "nii": lambda: volcast.distribute(mpi, nii),
        "ras-nii": lambda: volcast.distribute(mpi, ras_nii),
        "sagittal-ras-nrrd": lambda: volcast.distribute(mpi, sagittal_nrrd),
    }
    for label, make in sources.items():
        dvol = make()
        assert dvol.dims == (19, 17, 21), dvol.dims
        assert len(dvol.bricks) == mpi.size
        if mpi.rank == 0:
            results[f"ranged-{label}"] = np.array(dvol.ranged)
            results[f"reading-{label}"] = np.array(dvol.reading)
        for k, v in render_all(mpi, dvol, cameras_of(dvol)).items():
            results[f"{label}/{k}"] = v
    if mpi.rank == 0:
        np.savez(out, **results)


def case_mpi4py(mpi_unused, out):
    """mpi4py initialised MPI first: volcast's session joins it and leaves finalising to it."""
    from mpi4py import MPI

    world = MPI.COMM_WORLD.Get_rank(), MPI.COMM_WORLD.Get_size()
    mpi = volcast.MpiSession()
    assert (mpi.rank, mpi.size) == world, ((mpi.rank, mpi.size), world)
    again = volcast.MpiSession()  # the same session (a second MPI_Init would fail)
    assert (again.rank, again.size) == world
    dvol = volcast.distribute(mpi, volcast.Volume(random_volume(5)))
    img = volcast.DistributedRenderer(mpi).render(dvol, size=16)
    if mpi.rank == 0:
        np.savez(out, image=img.array)


def case_halves(out_prefix, seed):
    """mpi4py splits the ranks into two groups (even and odd); each renders its own volume over a
    session on its group, side by side; each group's first rank saves its images."""
    from mpi4py import MPI

    world = MPI.COMM_WORLD
    try:  # what a rank in none of a split's groups holds
        volcast.MpiSession(MPI.COMM_NULL)
        raise AssertionError("a session on MPI.COMM_NULL was made")
    except ValueError as e:
        assert "MPI_COMM_NULL" in str(e), e
    color = world.Get_rank() % 2
    group = world.Split(color, world.Get_rank())
    mpi = volcast.MpiSession(group)
    assert (mpi.rank, mpi.size) == (group.Get_rank(), group.Get_size())
    vol = volcast.Volume(random_volume(int(seed) + color), spacing=(1.0, 1.3, 0.8))
    dvol = volcast.distribute(mpi, vol)
    assert len(dvol.bricks) == group.Get_size()
    images = render_all(mpi, dvol, cameras_of(dvol))
    world.Barrier()  # the caller's own traffic, between volcast's collectives
    if mpi.rank == 0:
        np.savez(f"{out_prefix}{color}.npz", **images)
    group.Free()


def main():
    case, out, *args = sys.argv[1:]
    if case == "mpi4py":
        case_mpi4py(None, out)
        return
    if case == "halves":
        case_halves(out, *args)
        return
    mpi = volcast.MpiSession()
    if case == "sources":
        case_sources(mpi, out, *args)
    elif case == "missing":
        volcast.distribute(mpi, args[0])  # raises on every rank
    else:
        raise SystemExit(f"unknown case {case}")


if __name__ == "__main__":
    main()
