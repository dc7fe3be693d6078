"""The dashboard at / in a real browser (headless Chromium over WebDriver) against a granlabd
with real jobs: the page loads without console errors and from this server only, the job list
shows a submitted job and its progress changes while it runs, the job's plots appear when it
ends, a run's frames are drawn, and with a token the page asks for it. Screenshots are kept in
BUILD/test-artifacts/dashboard/. One ctest entry per test.
    python3 -m pytest -c tests/pytest.ini tests/integration/dashboard_browser_test.py --build-dir B"""
import os

import pytest

from daemon_process import Daemon, small_scene
from headless_browser import Browser


@pytest.fixture
def artifacts(build_dir):
    d = os.path.join(build_dir, "test-artifacts", "dashboard")
    os.makedirs(d, exist_ok=True)
    return d


@pytest.fixture
def browser():
    b = Browser()
    yield b
    b.close()


def base(daemon):
    return f"http://127.0.0.1:{daemon.port}/"


def no_errors(browser, origin):
    """Nothing in the console at level SEVERE, no script error, nothing loaded from elsewhere."""
    severe = [e for e in browser.console() if e["level"] == "SEVERE"]
    assert severe == []
    assert browser.run("return window.granlabErrors") == []
    resources = browser.run("return performance.getEntriesByType('resource').map(e => e.name)")
    assert resources and all(r.startswith(origin) for r in resources), resources


def fc_search():
    scene = small_scene(frequency=1.0, measured_cycles=2)
    scene["run"]["transient_cycles"] = 1
    return {"kind": "fc_search", "scene": scene, "amplitude": 0.03, "tolerance": 0.1,
            "max_runs": 12}


def test_the_queue_follows_a_job_and_its_page_shows_the_plots(build_dir, browser, artifacts):
    d = Daemon(build_dir, workers=1).start()
    try:
        status, job, _ = d.request("POST", "/v1/jobs", fc_search())
        assert status == 202, job
        browser.open(base(d))
        row = f'document.querySelector(\'#jobs tr[data-job="{job["id"]}"]\')'
        # The progress is "P % · runs D/N · ETA …": the percentage itself must move (the ETA
        # text alone changing would not show the steps advancing).
        percent = f"parseFloat({row}.querySelector('.progress-text').textContent)"
        first = browser.wait_for(f"const r = {row}; return r && r.dataset.state === 'running' "
                                 f"&& String({percent})", what="the running job in the list")
        later = browser.wait_for(f"const p = {percent}; return p > {first} && String(p)",
                                 what="its progress changing")
        assert float(later) > float(first)
        browser.screenshot(os.path.join(artifacts, "queue.png"))
        browser.wait_for(f"return {row}.dataset.state === 'succeeded'", timeout=240,
                         what="the job succeeding")
        browser.open(base(d) + f"#/jobs/{job['id']}")
        points = browser.wait_for("return document.querySelectorAll('svg.plot-fc .points circle')"
                                  ".length", what="the T_gran plot")
        runs = d.get(f"/v1/jobs/{job['id']}/runs")["runs"]
        assert points == sum(r["state"] == "succeeded" for r in runs)
        result = d.get(f"/v1/jobs/{job['id']}/result")
        fc = result["amplitudes"][0]["fc"]["value"]
        label = browser.run("return document.querySelector('svg.plot-fc .vline + text').textContent")
        assert label.startswith(f"f_c = {fc:.3f}"), label
        assert browser.run("return document.querySelectorAll('svg.plot-exponent').length") == 2
        assert browser.run("return document.querySelectorAll('#runs tbody tr').length") == len(runs)
        browser.screenshot(os.path.join(artifacts, "job.png"))
        no_errors(browser, base(d))
    finally:
        d.stop()


def test_a_run_page_draws_its_frames_and_its_cycle(build_dir, browser, artifacts):
    d = Daemon(build_dir, workers=1).start()
    try:
        scene = small_scene(frequency=2.0, measured_cycles=2)
        scene["output"] = {"snapshots": {"every_cycles": 1, "phases": [0, 0.25, 0.5, 0.75]}}
        status, job, _ = d.request("POST", "/v1/jobs", {"kind": "run", "scene": scene})
        assert status == 202, job
        assert d.wait_job(job["id"])["state"] == "succeeded"
        run = d.get(f"/v1/jobs/{job['id']}/runs")["runs"][0]["id"]
        browser.open(base(d) + f"#/runs/{run}")
        caption = browser.wait_for("const c = document.querySelector('#frame-caption'); "
                                   "return c && c.textContent.startsWith('frame') && c.textContent",
                                   what="the snapshot viewer")
        assert caption.startswith("frame 1/8 "), caption
        # Discs drawn: coloured (not grey or white) pixels on the canvas.
        coloured = browser.run("""
            const c = document.querySelector('#layer'), ctx = c.getContext('2d');
            const px = ctx.getImageData(0, 0, c.width, c.height).data; let n = 0;
            for (let i = 0; i < px.length; i += 4)
              if (px[i + 3] > 0 && Math.max(px[i], px[i+1], px[i+2]) - Math.min(px[i], px[i+1], px[i+2]) > 60) n++;
            return n;""")
        assert coloured > 1000, coloured
        browser.run("const s = document.querySelector('#frame'); s.value = 5; "
                    "s.dispatchEvent(new Event('input'));")
        assert browser.run("return document.querySelector('#frame-caption').textContent") \
            .startswith("frame 6/8 ")
        assert browser.run("return document.querySelectorAll('svg.plot-phase polyline').length") == 3
        browser.screenshot(os.path.join(artifacts, "run.png"))
        no_errors(browser, base(d))
    finally:
        d.stop()


def test_with_a_token_the_page_asks_for_it_and_sends_it(build_dir, browser, tmp_path):
    token = tmp_path / "token"
    token.write_text("s3cret-lab-token\n")
    token.chmod(0o600)
    d = Daemon(build_dir, workers=1, extra_args=["--token-file", str(token)]).start()
    try:
        browser.open(base(d))
        browser.wait_for("return !document.querySelector('#token-form').hidden",
                         what="the token form")
        ask = ("const i = document.querySelector('#token-input'); i.value = arguments[0]; "
               "document.querySelector('#token-form button').click();")
        browser.run(ask, "wrong")
        assert browser.wait_for("const f = document.querySelector('#token-form'); return !f.hidden "
                                "&& document.querySelector('#token-error').textContent",
                                what="the refusal") == "that token is not this server's"
        status, job, _ = d.request("POST", "/v1/jobs", {"kind": "run", "scene": small_scene()},
                                   headers={"Authorization": "Bearer s3cret-lab-token"})
        assert status == 202, job
        browser.run(ask, "s3cret-lab-token")
        browser.wait_for("return document.querySelector('#token-form').hidden && "
                         f"document.querySelector('#jobs tr[data-job=\"{job['id']}\"]')",
                         what="the job listed with the token")
        assert browser.run("return sessionStorage.getItem('granlab-token')") == "s3cret-lab-token"
        # The 401s the page met before it had the token are the only console errors.
        severe = [e for e in browser.console() if e["level"] == "SEVERE"]
        assert all("401" in e["message"] for e in severe), severe
        assert browser.run("return window.granlabErrors") == []
    finally:
        d.stop()


def test_leaving_a_page_stops_what_it_was_doing(build_dir, browser):
    """Job page, then a run page, then the queue, each left while it loads: no page shows
    another's content, no error, and the long polls and frame reads of a page left end."""
    d = Daemon(build_dir, workers=1).start()
    try:
        scene = small_scene(frequency=2.0, measured_cycles=2)
        scene["output"] = {"snapshots": {"every_cycles": 1, "phases": [k / 20 for k in range(20)]}}
        status, job, _ = d.request("POST", "/v1/jobs", {"kind": "run", "scene": scene})
        assert d.wait_job(job["id"])["state"] == "succeeded"
        run = d.get(f"/v1/jobs/{job['id']}/runs")["runs"][0]["id"]
        for _ in range(3):  # hop quickly between the three views
            browser.open(base(d) + f"#/runs/{run}")
            browser.run(f"location.hash = '#/jobs/{job['id']}'")
            browser.run("location.hash = '#/'")
        browser.wait_for(f"return document.querySelector('#jobs tr[data-job=\"{job['id']}\"]')",
                         what="the queue")
        import time
        time.sleep(3)  # what the pages left would still have written by now
        assert browser.run("return document.querySelectorAll('#view > div').length") == 1
        assert browser.run("return document.querySelector('#layer, #runs, #events')") is None
        assert browser.run("return document.querySelector('h1').textContent") == "Jobs"
        assert browser.run("return window.granlabErrors") == []
        # A job that does not exist: said on its page, and not asked for again and again.
        browser.run("location.hash = '#/jobs/999'")
        assert "999" in browser.wait_for("const e = document.querySelector('#job-head .error'); "
                                         "return e && e.textContent", what="the refusal")
        polls = browser.run("return performance.getEntriesByType('resource')"
                            ".filter(e => e.name.includes('/v1/jobs/999/')).length")
        time.sleep(4)
        assert browser.run("return performance.getEntriesByType('resource')"
                           ".filter(e => e.name.includes('/v1/jobs/999/')).length") == polls
    finally:
        d.stop()
