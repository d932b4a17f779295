"""evalfis and train release the GIL, run in parallel and give the same numbers
whatever the thread count."""

import concurrent.futures
import os
import subprocess
import sys
import textwrap

import numpy as np

import anfis


def test_threaded_evalfis_is_deterministic(repo):
    fis = anfis.read(repo / "datasets/models/altitude-imitation.json")
    rng = np.random.default_rng(4)
    xs = [rng.uniform(-3, 3, (50_000, 2)) for _ in range(8)]
    alone = [fis.evalfis(x) for x in xs]
    with concurrent.futures.ThreadPoolExecutor(max_workers=8) as pool:
        together = list(pool.map(fis.evalfis, xs))
    for a, b in zip(alone, together):
        assert np.array_equal(a, b)
    # Row by row is the same as the parallel batch.
    assert np.array_equal(np.concatenate([fis.evalfis(r) for r in xs[0][:300]]), alone[0][:300])


def test_one_core_gives_the_same_bits(repo, tmp_path, sinc):
    if not hasattr(os, "sched_setaffinity"):
        return
    x, y = sinc
    big = np.tile(x, (20, 1))
    np.save(tmp_path / "x.npy", big)
    np.save(tmp_path / "y.npy", np.tile(y, 20))
    script = textwrap.dedent(
        f"""
        import os, numpy as np, anfis
        os.sched_setaffinity(0, {{0}})
        x = np.load({str(tmp_path / "x.npy")!r}); y = np.load({str(tmp_path / "y.npy")!r})
        fis = anfis.train(x, y, mfs=3, epochs=3)
        np.save({str(tmp_path / "one.npy")!r}, fis.evalfis(x))
        """
    )
    subprocess.run([sys.executable, "-c", script], check=True)
    fis = anfis.train(big, np.tile(y, 20), mfs=3, epochs=3)
    assert np.array_equal(np.load(tmp_path / "one.npy"), fis.evalfis(big))


def test_codegen_from_many_threads_into_one_directory(repo, tmp_path):
    # Each call writes through temporaries of its own (they once shared one name per
    # process, so concurrent calls collided); every set is whole afterwards.
    fis = anfis.read(repo / "datasets/models/altitude-imitation.json")
    jobs = [("c" if k % 2 else "rust", f"alt{k}") for k in range(16)]
    many, alone = tmp_path / "many", tmp_path / "alone"
    with concurrent.futures.ThreadPoolExecutor(max_workers=8) as pool:
        results = list(pool.map(lambda j: fis.codegen(many, lang=j[0], name=j[1]), jobs))
    for (lang, name), summary in zip(jobs, results):
        assert summary["name"] == name
        one = fis.codegen(alone, lang=lang, name=name)
        for f in one["files"]:
            rel = os.path.relpath(f, alone)
            assert (many / rel).read_bytes() == (alone / rel).read_bytes(), rel
    assert not [p for p in many.rglob("*") if ".tmp-" in p.name]
