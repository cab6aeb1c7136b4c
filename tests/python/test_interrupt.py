"""Ctrl-C and the progress callback stop a render after the current pass, with the partial result."""
import os
import signal
import threading
import time

import numpy as np
import pytest

import rendeq


def long_scene(box_dict):
    box_dict["camera"]["resolution"] = [32, 32]
    return rendeq.load_dict(box_dict)


def test_progress_callback_keyboard_interrupt(box_dict):
    calls = []

    def progress(spp, seconds):
        calls.append((spp, seconds))
        if len(calls) == 2:
            raise KeyboardInterrupt

    scene = long_scene(box_dict)
    with pytest.raises(rendeq.Interrupted) as e:
        rendeq.render(scene, spp=1 << 24, progress=progress)
    r = e.value.result
    assert isinstance(e.value, KeyboardInterrupt)
    assert r.stats["stop_reason"] == "interrupted" and 0 < r.spp < 1 << 24
    assert r.spp >= calls[-1][0] and calls[0][0] < calls[1][0]
    # the partial result is the render of its sample count
    full = rendeq.render(scene, spp=r.spp)
    assert np.array_equal(full.image, r.image)


def test_sigint_from_a_timer_thread(box_dict):
    scene = long_scene(box_dict)
    timer = threading.Timer(0.5, lambda: os.kill(os.getpid(), signal.SIGINT))
    t0 = time.monotonic()
    timer.start()
    with pytest.raises(KeyboardInterrupt) as e:
        rendeq.render(scene, spp=1 << 24)
    timer.join()
    assert time.monotonic() - t0 < 20
    assert isinstance(e.value, rendeq.Interrupted)
    assert e.value.result is None or e.value.result.stats["stop_reason"] == "interrupted"


def test_three_sigints_50ms_apart_keep_the_partial_result(box_dict):
    """Issue 29: Ctrl-C pressed three times (SIGINT 50 ms apart) is one request: the render stops with
    Interrupted and its partial result, never a plain KeyboardInterrupt from a later SIGINT."""
    box_dict["camera"]["resolution"] = [96, 96]  # passes of more than 0.1 s: the later SIGINTs land while stopping
    scene = rendeq.load_dict(box_dict)
    active = [True]
    late = []

    def handler(sig, frame):  # the default handler's KeyboardInterrupt, only while the render runs
        if active[0]:
            raise KeyboardInterrupt
        late.append(sig)

    def send():
        for _ in range(3):
            os.kill(os.getpid(), signal.SIGINT)
            time.sleep(0.05)

    old = signal.signal(signal.SIGINT, handler)
    try:
        timer = threading.Timer(1.0, send)
        timer.start()
        with pytest.raises(KeyboardInterrupt) as e:
            try:
                rendeq.render(scene, spp=1 << 24, threads=2)
            finally:
                active[0] = False
        timer.join()
    finally:
        signal.signal(signal.SIGINT, old)
    assert type(e.value) is rendeq.Interrupted, f"a plain {type(e.value).__name__} lost the partial result"
    assert e.value.result is not None and e.value.result.stats["stop_reason"] == "interrupted"


def test_other_exception_from_progress(box_dict):
    def progress(spp, seconds):
        raise RuntimeError("stop here")

    with pytest.raises(RuntimeError, match="stop here") as e:
        rendeq.render(long_scene(box_dict), spp=1 << 24, progress=progress)
    assert e.value.partial_result.spp > 0


def test_gil_released(box_dict):
    """Another Python thread runs while a render does (the render waits without the GIL)."""
    scene = long_scene(box_dict)
    ticks = []
    stop = threading.Event()

    def count():
        while not stop.is_set():
            ticks.append(1)
            time.sleep(0.001)

    t = threading.Thread(target=count)
    t.start()
    try:
        rendeq.render(scene, spp=256, threads=1)
    finally:
        stop.set()
        t.join()
    assert len(ticks) > 5
