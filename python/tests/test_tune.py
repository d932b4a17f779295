"""anfis.tune: the CLI's files byte for byte whoever flies the flights (this process, a
thread pool, a process pool, a local Ray cluster), failures that name the task, and no
partial output."""

import concurrent.futures as cf
import json
import os
import subprocess

import pytest

import anfis


@pytest.fixture
def small(repo, tmp_path):
    """datasets/tune.json cut to seconds of work (a config of this test's own)."""
    with open(repo / "datasets" / "tune.json") as f:
        v = json.load(f)
    v.update(seed=7, flights=3, vertex_flights=2, duration=3.0)
    v["rounds"] = {"validation_flights": 4, "add_worst": 1, "extra": 0}
    v["pd_search"] = {"generations": 2, "sigma": 0.3, "population": 5}
    v["anfis_scale_search"] = {"generations": 2, "sigma": 0.3, "population": 5}
    v["anfis_search"] = {"generations": 1, "sigma": 0.05, "population": 5}
    path = tmp_path / "tune.json"
    path.write_text(json.dumps(v))
    return path


def files(d):
    return {f: (d / f).read_bytes() for f in sorted(os.listdir(d))}


def cli_tune(cli, repo, config, out, controller):
    r = subprocess.run(
        [cli, "tune", "--controller", controller, "--models", str(repo / "datasets" / "models"),
         "--config", str(config), "--out-dir", str(out), "--json", "--quiet"],
        capture_output=True, text=True, check=True)
    return json.loads(r.stdout)


@pytest.mark.parametrize("controller", ["pd", "anfis"])
def test_every_executor_writes_the_clis_bytes(cli, repo, small, tmp_path, controller):
    models = repo / "datasets" / "models"
    want = cli_tune(cli, repo, small, tmp_path / "cli", controller)
    expected = files(tmp_path / "cli")
    assert len(expected) == (2 if controller == "pd" else 3)
    runs = {"default": None, "threads": cf.ThreadPoolExecutor(2), "processes": cf.ProcessPoolExecutor(2)}
    for name, ex in runs.items():
        out = tmp_path / name
        got = anfis.tune(small, controller=controller, models=models, out_dir=out, executor=ex,
                         quiet=True)
        assert files(out) == expected, name
        assert {k: v for k, v in got.items() if k != "files"} == \
            {k: v for k, v in want.items() if k != "files"}, name
        if ex is not None:
            ex.shutdown()


def doomed(item, flight):
    """The item with its batch corrupted when it holds `flight`: the task then fails in
    the worker itself."""
    ctx, tasks, label = item
    if f'"name":"{flight}"' not in tasks:
        return item
    return (ctx, tasks.replace('"point"', '"spot"', 1), label)


class Failing:
    """Runs batches in this thread, one task each; the one holding `flight` fails in the
    worker (or, with `error`, the executor itself raises it there)."""

    batch = 1

    def __init__(self, flight, error=None):
        self.flight, self.error = flight, error

    def map(self, fn, items):
        out = []
        for item in items:
            if self.error and doomed(item, self.flight) is not item:
                raise self.error("stopped")
            out.append(fn(doomed(item, self.flight)))
        return out


def test_a_failed_task_names_its_candidate_and_flight_and_writes_nothing(repo, small, tmp_path):
    out = tmp_path / "out"
    with pytest.raises(RuntimeError, match=r"candidate \d+, flight tune-2.*nothing was written") as e:
        anfis.tune(small, controller="pd", models=repo / "datasets" / "models", out_dir=out,
                   executor=Failing("tune-2"), quiet=True)
    assert isinstance(e.value.__cause__, RuntimeError)
    assert not out.exists() or os.listdir(out) == []


def test_an_interrupt_leaves_no_partial_output(repo, small, tmp_path):
    out = tmp_path / "out"
    out.mkdir()
    (out / "pd-tuned.json").write_text("previous")
    with pytest.raises(KeyboardInterrupt):
        anfis.tune(small, controller="pd", models=repo / "datasets" / "models", out_dir=out,
                   executor=Failing("tune-1", KeyboardInterrupt), quiet=True)
    assert files(out) == {"pd-tuned.json": b"previous"}


def test_bad_arguments_raise_value_errors(repo, small, tmp_path):
    models = repo / "datasets" / "models"
    with pytest.raises(ValueError, match="controller"):
        anfis.tune(small, controller="lqr", models=models, out_dir=tmp_path / "o")
    with pytest.raises(ValueError, match="workers"):
        anfis.ray_executor(workers=0)
    bad = tmp_path / "bad.json"
    bad.write_text('{"flights": -1}')
    with pytest.raises(ValueError, match="bad.json"):
        anfis.tune(bad, controller="pd", models=models, out_dir=tmp_path / "o")


def test_progress_is_one_line_per_generation(repo, small, tmp_path, capfd):
    anfis.tune(small, controller="pd", models=repo / "datasets" / "models", out_dir=tmp_path / "o")
    lines = [l for l in capfd.readouterr().err.splitlines() if l.startswith("tune: generation")]
    assert len(lines) == 4 and lines[-1].startswith("tune: generation 4/4")


def _ray():
    try:
        import ray  # noqa: F401
    except ImportError:
        if os.environ.get("CI") == "true":
            pytest.fail("Ray is not installed (.ci/run installs it)")
        pytest.skip("Ray is not installed: pip install ./python[ray]")
    return ray


def test_ray_executor_on_a_local_cluster(cli, repo, small, tmp_path):
    ray = _ray()
    if ray.is_initialized():
        ray.shutdown()
    models = repo / "datasets" / "models"
    with pytest.raises(RuntimeError, match="not initialized"):
        anfis.tune(small, controller="anfis", models=models, out_dir=tmp_path / "x",
                   executor=anfis.ray_executor(), quiet=True)
    cli_tune(cli, repo, small, tmp_path / "cli", "anfis")
    expected = files(tmp_path / "cli")
    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    try:
        assert anfis.ray_executor().workers == 2
        for w in (1, 2):
            out = tmp_path / f"ray{w}"
            anfis.tune(small, controller="anfis", models=models, out_dir=out,
                       executor=anfis.ray_executor(workers=w), quiet=True)
            assert files(out) == expected, w
        # A task that fails in its worker fails the generation, named, nothing written.
        out = tmp_path / "failed"

        class RayFailing(Failing):
            def __init__(self):
                super().__init__("tune-1")
                self.inner = anfis.ray_executor(workers=2, batch=1)

            def map(self, fn, items):
                return self.inner.map(fn, [doomed(i, self.flight) for i in items])

        with pytest.raises(RuntimeError, match=r"flight tune-1"):
            anfis.tune(small, controller="anfis", models=models, out_dir=out,
                       executor=RayFailing(), quiet=True)
        assert not out.exists() or os.listdir(out) == []
    finally:
        ray.shutdown()
