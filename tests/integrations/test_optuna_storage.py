"""create_problem_study: in memory by default, journal files, URLs, seeds; a study killed with SIGKILL
resumes with no completed trial lost; two processes share one study."""

import os
import signal
import subprocess
import sys
import textwrap
import time

import optuna
import pytest

from flexmech_problems import get_problem
from flexmech_problems.integrations import optuna as fo

from .conftest import check_reported

COMPLETE = optuna.trial.TrialState.COMPLETE
RUNNING = optuna.trial.TrialState.RUNNING


def test_default_storage_is_in_memory_and_writes_nothing(tmp_path, monkeypatch, slider_crank):
    monkeypatch.chdir(tmp_path)
    study = fo.create_problem_study(slider_crank, seed=0)
    assert study.study_name == "slider-crank-combined"
    assert isinstance(study._storage, optuna.storages.InMemoryStorage)
    study.optimize(fo.make_objective(slider_crank), n_trials=2)
    assert list(tmp_path.iterdir()) == []  # like optuna.create_study: no file, no lock
    assert fo.create_problem_study is not optuna.create_study


def test_journal_file_resumes(tmp_path, slider_crank):
    path = tmp_path / "sc.log"
    study = fo.create_problem_study(slider_crank, storage=path, seed=0)
    assert isinstance(study._storage, optuna.storages.JournalStorage) and path.is_file()
    assert study.user_attrs["flexmech_problem"]["variables"] == list(slider_crank.variables)
    study.optimize(fo.make_objective(slider_crank), n_trials=3)
    again = fo.create_problem_study(slider_crank, storage=path)  # load_if_exists=True: the same study
    assert [t.params for t in again.trials] == [t.params for t in study.trials]
    with pytest.raises(optuna.exceptions.DuplicatedStudyError):
        fo.create_problem_study(slider_crank, storage=path, load_if_exists=False)


def test_old_name_is_deprecated_and_keeps_its_journal_default(tmp_path, monkeypatch, slider_crank):
    monkeypatch.chdir(tmp_path)
    with pytest.warns(DeprecationWarning, match="create_problem_study"):
        study = fo.create_study(slider_crank, seed=0)
    assert isinstance(study._storage, optuna.storages.JournalStorage)
    assert (tmp_path / "slider-crank-combined.optuna.log").is_file()


def test_names_and_directions(tmp_path, slider_crank_multi, four_bar):
    assert fo.default_study_name(slider_crank_multi) == "slider-crank-multi"
    assert fo.default_study_name(get_problem("four-bar-crank-path")) == "four-bar-crank-path"
    study = fo.create_problem_study(slider_crank_multi, storage=tmp_path / "m.log", sampler="nsga2", seed=0)
    assert study.directions == [optuna.study.StudyDirection.MINIMIZE] * 3
    assert isinstance(study.sampler, optuna.samplers.NSGAIISampler)
    with pytest.raises(ValueError, match="another problem"):  # same name, other problem
        fo.create_problem_study(four_bar, storage=tmp_path / "m.log", study_name="slider-crank-multi")
    narrow = type(four_bar)(bounds={"l1": (150.0, 250.0)}, **four_bar.model_options)
    fo.create_problem_study(four_bar, storage=tmp_path / "f.log")
    with pytest.raises(ValueError, match="xl"):
        fo.create_problem_study(narrow, storage=tmp_path / "f.log")
    with pytest.raises(ValueError, match="seed"):
        fo.create_problem_study(four_bar, storage=optuna.storages.InMemoryStorage(),
                        sampler=optuna.samplers.TPESampler(seed=1), seed=1)


def test_sqlite_url(tmp_path, four_bar):
    url = f"sqlite:///{tmp_path / 'studies.db'}"
    study = fo.create_problem_study(four_bar, storage=url, sampler="random", seed=0)
    fo.optimize_batched(study, four_bar, 5, 5)
    again = fo.create_problem_study(four_bar, storage=url)
    assert len(again.trials) == 5
    for t in again.trials:
        check_reported(t, four_bar)


def test_same_seed_and_sampler_reproduce_a_study(tmp_path, four_bar):
    runs = []
    for k in range(2):
        study = fo.create_problem_study(four_bar, storage=tmp_path / f"run{k}.log", sampler="tpe", seed=7)
        study.optimize(fo.make_objective(four_bar), n_trials=14)  # 10 random start-up + 4 TPE
        runs.append([(t.params, t.values, t.user_attrs) for t in study.trials])
    assert runs[0] == runs[1]
    other = fo.create_problem_study(four_bar, storage=tmp_path / "other.log", sampler="tpe", seed=8)
    other.optimize(fo.make_objective(four_bar), n_trials=2)
    assert other.trials[0].params != runs[0][0][0]


WORKER = textwrap.dedent("""
    import os, sys, time
    from flexmech_problems import get_problem
    from flexmech_problems.integrations.optuna import create_problem_study, optimize_batched
    storage, seed, n_trials, batch = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
    problem = get_problem("four-bar-combined")
    study = create_problem_study(problem, storage=storage, study_name="shared", sampler="tpe", seed=seed)
    if len(sys.argv) > 5:  # start together: wait for the go file
        open(sys.argv[5] + f".{seed}", "w").close()
        while not os.path.exists(sys.argv[5]):
            time.sleep(0.01)
    print("start", time.time(), flush=True)
    optimize_batched(study, problem, n_trials, batch)
    print("end", time.time(), flush=True)
""")


def _worker(tmp_path, storage, seed, n_trials, batch, *extra):
    script = tmp_path / "worker.py"
    script.write_text(WORKER)
    env = dict(os.environ, OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1")
    return subprocess.Popen([sys.executable, str(script), str(storage), str(seed), str(n_trials), str(batch), *map(str, extra)],
                            env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT)


def _complete(storage):
    study = optuna.load_study(study_name="shared", storage=storage)
    return [t for t in study.get_trials(deepcopy=False) if t.state == COMPLETE]


def test_a_killed_study_resumes_without_losing_completed_trials(tmp_path, four_bar):
    path = tmp_path / "killed.optuna.log"
    batch, n_more = 4, 12
    proc = _worker(tmp_path, path, 0, 100_000, batch)  # would run for minutes
    try:
        deadline = time.monotonic() + 90
        done = []
        while len(done) < 12:
            assert proc.poll() is None, proc.stdout.read().decode()
            assert time.monotonic() < deadline, "the worker completed no trial in time"
            time.sleep(0.2)
            if path.exists():
                try:
                    done = _complete(fo.journal_storage(path))
                except KeyError:  # the study is not created yet
                    pass
    finally:
        proc.send_signal(signal.SIGKILL)
        proc.wait(timeout=30)
    assert proc.returncode == -signal.SIGKILL
    before = {t.number: (t.params, t.values, t.user_attrs) for t in _complete(fo.journal_storage(path))}
    assert len(before) >= 12

    # resuming needs no wait: the journal lock died with the worker (see FlockLock)
    study = fo.create_problem_study(four_bar, storage=path, study_name="shared", sampler="tpe", seed=1)
    n_complete = len(study.get_trials(states=(COMPLETE,)))
    assert n_complete == len(before)
    # the total from what the worker finished: an idle fast machine finished 52 trials between
    # the poll that saw 12 and the kill, past the fixed total of 48 this test once had
    n_total = n_complete + n_more
    fo.optimize_batched(study, four_bar, n_more, batch)

    after = {t.number: t for t in study.get_trials(states=(COMPLETE,))}
    assert len(after) == n_total
    for number, (params, values, attrs) in before.items():  # every completed trial is still there
        assert (after[number].params, after[number].values, after[number].user_attrs) == (params, values, attrs)
    orphans = study.get_trials(states=(RUNNING,))  # those asked by the killed batch, if any
    assert len(orphans) <= batch and len(study.trials) == n_total + len(orphans)
    assert fo.is_feasible(study.best_trial)


def test_two_processes_optimize_one_study(tmp_path, four_bar):
    storage = tmp_path / "shared.optuna.log"  # both workers create-or-load the study
    go = tmp_path / "go"
    procs = [_worker(tmp_path, storage, seed, 12, 3, go) for seed in (1, 2)]
    deadline = time.monotonic() + 120
    while not all(os.path.exists(f"{go}.{seed}") for seed in (1, 2)):  # both have the study
        assert time.monotonic() < deadline and all(p.poll() is None for p in procs)
        time.sleep(0.05)
    go.touch()
    spans = []
    for p in procs:
        out, _ = p.communicate(timeout=180)
        assert p.returncode == 0, out.decode()
        times = dict(line.split() for line in out.decode().splitlines() if line.startswith(("start", "end")))
        spans.append((float(times["start"]), float(times["end"])))
    assert max(a for a, _ in spans) < min(b for _, b in spans)  # they ran at the same time
    study = fo.create_problem_study(four_bar, storage=storage, study_name="shared")
    trials = study.trials
    assert len(trials) == 24 and all(t.state == COMPLETE for t in trials)
    assert sorted(t.number for t in trials) == list(range(24))
    assert len({tuple(t.params.values()) for t in trials}) == 24  # different seeds, no duplicate
    for t in trials:
        check_reported(t, four_bar)


@pytest.mark.skipif(not hasattr(os, "fork"), reason="POSIX flock")
def test_the_journal_lock_dies_with_its_process(tmp_path):
    import fcntl

    path = tmp_path / "j.log"
    code = ("import os, signal, sys; from flexmech_problems.integrations.optuna import FlockLock;"
            "FlockLock(sys.argv[1]).acquire(); os.kill(os.getpid(), signal.SIGKILL)")
    proc = subprocess.run([sys.executable, "-c", code, str(path)], timeout=60)
    assert proc.returncode == -signal.SIGKILL
    fd = os.open(str(path) + ".flock", os.O_RDWR)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)  # free at once: no stale lock, no grace period
    finally:
        os.close(fd)
    storage = fo.journal_storage(path)
    assert isinstance(storage._backend._lock, fo.FlockLock)
    lock = fo.FlockLock(path)
    assert lock.acquire()
    lock.release()
    with pytest.raises(RuntimeError):
        lock.release()


def test_junk_journal_file_is_one_clear_error(tmp_path):
    """A damaged or foreign journal file: a ValueError naming the file, not a JSONDecodeError."""
    import json

    from flexmech_problems.integrations.optuna import journal_storage

    for name, content in (("junk.log", b"junk{{{\n{}\n"), ("foreign.log", b'{"op_code": 99}\n{"op_code": 0}\n'),
                          ("binary.log", bytes(range(256)) * 4 + b"\n\n")):
        path = tmp_path / name
        path.write_bytes(content)
        with pytest.raises(ValueError, match="not a readable Optuna journal file") as info:
            journal_storage(path)
        assert str(path) in str(info.value) and not isinstance(info.value, json.JSONDecodeError)
