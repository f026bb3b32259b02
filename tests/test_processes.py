"""The second process of tractionosc.processes: results, messages, errors, a death, ending it; and the main job
that runs half of its report there answering Ctrl-C and SIGTERM with its second process gone too."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest

from tractionosc.errors import UserInputError
from tractionosc.processes import SecondProcess


def test_results_come_back_by_job_in_any_order_with_the_messages_sent_before_them():
    messages = []
    jobs = [("math", "sqrt", (16.0,)), ("tractionosc.processes", "send", ("halfway",)), ("math", "hypot", (3.0, 4.0))]
    with SecondProcess(jobs, on_message=messages.append) as second:
        assert second.result(2) == 5.0
        assert messages == ["halfway"]
        assert second.result(0) == 4.0
        assert second.result(1) is None


def test_the_second_process_runs_with_ctrl_c_blocked_and_its_parent_s_mask_is_restored():
    before = signal.pthread_sigmask(signal.SIG_BLOCK, [])
    with SecondProcess([("signal", "pthread_sigmask", (signal.SIG_BLOCK, []))]) as second:
        assert signal.SIGINT in second.result(0)
    assert signal.pthread_sigmask(signal.SIG_BLOCK, []) == before


def test_an_exception_in_a_job_is_raised_again_and_the_later_jobs_do_not_run():
    with SecondProcess([("math", "sqrt", (-1.0,)), ("math", "sqrt", (4.0,))]) as second:
        with pytest.raises(ValueError, match="math domain error"):
            second.result(1)
        with pytest.raises(ValueError):
            second.result(0)


def test_a_second_process_that_dies_is_an_error_naming_its_exit_status():
    with SecondProcess([("os", "_exit", (3,)), ("math", "sqrt", (4.0,))]) as second:
        with pytest.raises(RuntimeError, match=r"exit status 3\) before job 1"):
            second.result(1)


def test_closing_ends_a_job_that_is_still_running():
    second = SecondProcess([("time", "sleep", (120.0,))])
    pid = second._process.pid
    start = time.monotonic()
    second.close()
    assert time.monotonic() - start < 5.0
    assert not Path(f"/proc/{pid}").exists() or "zombie" in Path(f"/proc/{pid}/status").read_text()


def test_a_message_handler_that_raises_is_raised_by_the_wait():
    def handler(message):
        raise KeyError(message)

    with SecondProcess([("tractionosc.processes", "send", ("x",)), ("time", "sleep", (60.0,))],
                       on_message=handler) as second:
        with pytest.raises(KeyError):
            second.result(1)


def test_the_main_job_takes_one_or_two_processes(tmp_path):
    from tractionosc.reproduce import run_reproduce

    with pytest.raises(UserInputError, match="processes"):
        run_reproduce(tmp_path / "report", processes=3)
    proc = subprocess.run([sys.executable, "-m", "tractionosc", "reproduce", "--processes", "0", "--out",
                           str(tmp_path / "report")], capture_output=True, text=True)
    assert proc.returncode == 2 and "--processes" in proc.stderr and "1 or 2" in proc.stderr, proc.stderr
    assert "Traceback" not in proc.stderr
    assert not (tmp_path / "report").exists()


def test_a_section_of_the_report_is_the_same_in_the_second_process(tmp_path):
    """The lines, figures and interactive specifications of a section run here and in the second process."""
    from tractionosc.reproduce import run_section

    for name in ("here", "there"):
        (tmp_path / name).mkdir()
    here = run_section("fatigue_section", tmp_path / "here")
    with SecondProcess([("tractionosc.reproduce", "run_section", ("fatigue_section", tmp_path / "there"))]) as s:
        there = s.result(0)
    assert here[0] == there[0]
    assert [p.name for p in here[1]] == [p.name for p in there[1]]
    assert here[2] == there[2] and here[2]


def _children(pid: int) -> list[int]:
    try:
        text = Path(f"/proc/{pid}/task/{pid}/children").read_text()
    except OSError:
        return []
    return [int(c) for c in text.split()]


@pytest.mark.skipif(not Path("/proc/self/task").exists(), reason="children are read from Linux /proc")
@pytest.mark.parametrize("sig,code,word", [(signal.SIGINT, 130, "interrupted"), (signal.SIGTERM, 143, "terminated")])
def test_ctrl_c_or_sigterm_ends_the_main_job_and_its_second_process(tmp_path, sig, code, word):
    """Ctrl-C at a terminal goes to the whole process group; SIGTERM to the main process only."""
    proc = subprocess.Popen([sys.executable, "-m", "tractionosc", "reproduce", "--no-progress", "--out",
                             str(tmp_path / "report")], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            start_new_session=True)
    try:
        deadline = time.monotonic() + 120
        while not _children(proc.pid):
            assert proc.poll() is None, proc.communicate()[1][-2000:]
            assert time.monotonic() < deadline, "no second process after 120 s"
            time.sleep(0.05)
        second = _children(proc.pid)[0]
        time.sleep(1.0)  # both at work
        if sig == signal.SIGINT:
            os.killpg(proc.pid, sig)
        else:
            proc.send_signal(sig)
        _, err = proc.communicate(timeout=30)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
    assert proc.returncode == code, err[-2000:]
    assert err.strip().splitlines()[-1] == f"tractionosc: {word}", err[-2000:]
    deadline = time.monotonic() + 10
    while Path(f"/proc/{second}").exists() and "zombie" not in Path(f"/proc/{second}/status").read_text().lower():
        assert time.monotonic() < deadline, "the second process outlived the main job"
        time.sleep(0.05)
