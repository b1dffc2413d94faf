"""Benchmark of the explorer (`fullcar serve`): what a user waits for, timed on the release binary.

- a slider moved to the time history drawn again, in headless Chromium (median and worst of 20
  moves; the page's own clock, from the change to the plots redrawn);
- a 471-speed sweep request (3:50:0.1 m/s), peaks only and every column (best of 5);
- 50 requests at once from localhost, ten rounds: every one answered, and the server's resident
  memory after each round (it must stay flat).

Run from the repository's root, after `cargo build --release`, with Playwright and Debian's
Chromium (as .ci/run installs them):

    python crates/fullcar-cli/benches/explorer.py [target/release/fullcar]
"""

import concurrent.futures
import json
import os
import re
import statistics
import subprocess
import sys
import time
import urllib.request

BIN = sys.argv[1] if len(sys.argv) > 1 else "target/release/fullcar"
CHROMIUM = os.environ.get("CHROMIUM", "/usr/bin/chromium")


def post(base, path, body):
    request = urllib.request.Request(
        base + path, data=json.dumps(body).encode(), headers={"Content-Type": "application/json"}
    )
    with urllib.request.urlopen(request, timeout=120) as response:
        return response.status, response.read()


def rss_mib(pid):
    with open(f"/proc/{pid}/status") as f:
        for line in f:
            if line.startswith("VmRSS:"):
                return int(line.split()[1]) / 1024
    return float("nan")


def main():
    server = subprocess.Popen([BIN, "serve", "--port", "0"], stdout=subprocess.PIPE, text=True)
    line = server.stdout.readline()
    base = re.search(r"(http://127\.0\.0\.1:\d+)/", line).group(1)
    print(f"{os.cpu_count()} cores, {BIN}")
    try:
        slider(base)
        for outputs in (["peaks"], ["all"]):
            times = []
            for _ in range(5):
                start = time.perf_counter()
                status, _ = post(base, "/api/sweep", {"param": "speed", "from": 3, "to": 50, "step": 0.1, "outputs": outputs})
                times.append(time.perf_counter() - start)
                assert status == 200
            print(f"471-speed sweep request, outputs {outputs[0]}: best {min(times):.3f} s, worst {max(times):.3f} s")
        load(base, server.pid)
    finally:
        server.terminate()
        server.wait()


def slider(base):
    from playwright.sync_api import sync_playwright

    flags = ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
             "--disable-background-networking", "--disable-component-update", "--disable-sync"]
    with sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=CHROMIUM, args=flags)
        page = browser.new_page(viewport={"width": 1500, "height": 1000})
        page.goto(base + "/")
        page.wait_for_function("() => window.explorer && window.explorer.updates > 0")
        latencies, answers = [], []
        for k in range(20):
            count = page.evaluate("window.explorer.updates")
            page.locator("#slider-c_wz").fill(str(300 + 20 * k))
            page.wait_for_function(f"() => window.explorer.updates > {count}")
            latencies.append(page.evaluate("window.explorer.latency"))
            answers.append(page.evaluate("window.explorer.phases.answer"))
        browser.close()
    print(
        f"slider to time history drawn: median {statistics.median(latencies):.0f} ms, "
        f"worst {max(latencies):.0f} ms (20 moves), of which the request and its answer read: "
        f"median {statistics.median(answers):.0f} ms"
    )


def load(base, pid):
    body = {"car": {"c_wz": 1200}, "signals": ["t", "a_wz", "r_dz_ddot"]}
    memory = [rss_mib(pid)]
    slowest = 0.0
    for _ in range(10):
        start = time.perf_counter()
        with concurrent.futures.ThreadPoolExecutor(max_workers=50) as pool:
            statuses = list(pool.map(lambda _: post(base, "/api/simulate", body)[0], range(50)))
        slowest = max(slowest, time.perf_counter() - start)
        assert statuses == [200] * 50, statuses
        memory.append(rss_mib(pid))
    print(
        f"50 concurrent runs x 10 rounds: all 500 answered, the slowest round {slowest:.2f} s; "
        f"resident memory {memory[0]:.0f} MiB at start, then {', '.join(f'{m:.0f}' for m in memory[1:])} MiB"
    )


if __name__ == "__main__":
    main()
