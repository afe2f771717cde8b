#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""The web viewer in a real browser: headless Chromium driven by Selenium opens the page of
`polyvol serve`, orbits by dragging, changes the decimation level and the transfer function,
and compares what the page shows with `polyvol render` of the same camera and settings (the
server reports them with every frame): equal bits for the still PNG frames, within JPEG
tolerance for the moving ones. Also takes the README's screenshot of the page.

    test_viewer.py --polyvol build/cli/polyvol --data examples/data --out build/browser
"""
import argparse
import base64
import io
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np
from PIL import Image
from selenium import webdriver
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.action_chains import ActionChains
from selenium.webdriver.common.by import By
from selenium.webdriver.support.ui import Select

TIMEOUT = 60.0


def fail(message):
    print("FAIL:", message, file=sys.stderr)
    sys.exit(1)


def wait_for(driver, script, what, timeout=TIMEOUT):
    """Polls a JS expression until it is truthy; returns its value."""
    end = time.time() + timeout
    while time.time() < end:
        value = driver.execute_script("return " + script)
        if value:
            return value
        time.sleep(0.05)
    errors = driver.execute_script("return window.polyvol ? window.polyvol.errors : null")
    fail(f"timed out waiting for {what} (page errors: {errors})")


def data_url_pixels(url):
    assert url.startswith("data:image/png;base64,"), url[:40]
    return np.asarray(Image.open(io.BytesIO(base64.b64decode(url.split(",", 1)[1]))).convert("RGB"))


def png_pixels(path):
    return np.asarray(Image.open(path).convert("RGB"))


class Viewer:
    def __init__(self, args, inputs, tf):
        self.args = args
        self.inputs = inputs
        self.tmp = tempfile.mkdtemp(prefix="polyvol_browser_")
        cmd = [args.polyvol, "serve", *inputs, "--tf", tf, "--port", "0", "--json", "--token", "browsertest42",
               "--still-after", "0", "--budget", "20ms"]
        self.server = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        line = self.server.stdout.readline()
        if not line:
            fail("polyvol serve printed nothing: " + self.server.stderr.read())
        self.url = json.loads(line)["url"]
        options = webdriver.ChromeOptions()
        options.binary_location = args.chromium
        for flag in ["--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--no-proxy-server",
                     "--disable-quic", "--no-first-run", "--disable-background-networking", "--disable-component-update",
                     "--disable-sync", "--force-device-scale-factor=1", "--window-size=1300,900",
                     f"--user-data-dir={os.path.join(self.tmp, 'profile')}"]:
            options.add_argument(flag)
        self.driver = webdriver.Chrome(service=Service(args.chromedriver), options=options)

    def close(self):
        try:
            self.driver.quit()
        finally:
            self.server.send_signal(2)  # Ctrl-C: the server shuts down cleanly
            try:
                rc = self.server.wait(timeout=20)
            except subprocess.TimeoutExpired:
                self.server.kill()
                fail("polyvol serve did not stop on Ctrl-C")
            if rc != 0:
                fail(f"polyvol serve exited {rc} on Ctrl-C: {self.server.stderr.read()}")
            shutil.rmtree(self.tmp, ignore_errors=True)

    def js(self, script):
        return self.driver.execute_script("return " + script)

    def render_reference(self, header, name):
        """`polyvol render` with the options the server reported for this frame."""
        args = header["render_args"]
        if args is None:
            fail("the frame has no command-line form")
        tf_path = os.path.join(self.tmp, "tf.json")
        with open(tf_path, "w") as f:
            f.write(self.js("window.polyvol.lastState.tf_json"))
        args = [tf_path if a == "TF.json" else a for a in args]
        out = os.path.join(self.tmp, name + ".png")
        r = subprocess.run([self.args.polyvol, "render", *self.inputs, *args, "--out", out],
                           capture_output=True, text=True)
        if r.returncode != 0:
            fail(f"polyvol render {' '.join(args)} failed: {r.stderr}")
        return png_pixels(out)

    def wait_still_after(self, frame_id, what):
        return wait_for(self.driver,
                        f"(f => f && f.still && f.id > {frame_id} ? f : null)(window.polyvol.lastFrame)", what)

    def check_still(self, header, name):
        page = data_url_pixels(self.js("window.polyvol.frameDataURL()"))
        canvas = data_url_pixels(self.js("window.polyvol.canvasDataURL()"))
        ref = self.render_reference(header, name)
        if page.shape != ref.shape:
            fail(f"{name}: the page's frame is {page.shape}, polyvol render's {ref.shape}")
        differ = int(np.count_nonzero(np.any(page != ref, axis=2)))
        if differ:
            fail(f"{name}: {differ} pixels of the still frame differ from polyvol render's")
        if canvas.shape != ref.shape or np.any(canvas != ref):
            fail(f"{name}: the canvas does not show the still frame pixel for pixel")
        lit = int(np.count_nonzero(np.any(ref > 0, axis=2)))
        if lit < 0.05 * ref.shape[0] * ref.shape[1]:
            fail(f"{name}: only {lit} pixels are not black: the comparison would prove little")
        print(f"{name}: still frame {ref.shape[1]}x{ref.shape[0]} equals polyvol render's bit for bit "
              f"({lit} lit pixels, level {header['level']}, decimation {100 * header['decimation']:.1f}%)")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--polyvol", required=True)
    ap.add_argument("--data", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--chromium", default="/usr/bin/chromium")
    ap.add_argument("--chromedriver", default="/usr/bin/chromedriver")
    args = ap.parse_args()
    os.makedirs(args.out, exist_ok=True)
    inputs = [os.path.join(args.data, "bluntfinxyz.bin") + "+" + os.path.join(args.data, "bluntfinq.bin")]
    v = Viewer(args, inputs, os.path.join(args.data, "bluntfin_density_tf.json"))
    try:
        d = v.driver
        d.get(v.url + "&size=800x800")
        wait_for(d, "window.polyvol && window.polyvol.ready && window.polyvol.stillFrames >= 1", "the first frame")
        first = v.js("window.polyvol.lastFrame")
        if (first["width"], first["height"]) != (800, 800) or first["format"] != "png":
            fail(f"first frame {first['width']}x{first['height']} {first['format']}, wanted an 800x800 png")
        v.check_still(first, "first view")

        # Orbit: press and drag, and hold while a moving frame arrives.
        view = d.find_element(By.ID, "view")
        chain = ActionChains(d, duration=50)
        chain.move_to_element(view).click_and_hold()
        for _ in range(6):
            chain.move_by_offset(15, 6)
        chain.perform()
        moving = wait_for(d, "(f => f && !f.still ? f : null)(window.polyvol.lastFrame)",
                          "a moving frame")
        time.sleep(0.5)  # the newest moving view's frame
        moving = v.js("window.polyvol.lastFrame")
        if moving["still"] or moving["format"] != "jpeg":
            fail(f"while dragging the frame is {moving['format']}, still={moving['still']}")
        page = data_url_pixels(v.js("window.polyvol.frameDataURL()"))
        ref = v.render_reference(moving, "moving")
        if page.shape != ref.shape:
            fail(f"moving frame {page.shape} against polyvol render's {ref.shape}")
        mse = float(np.mean((page.astype(float) - ref.astype(float)) ** 2))
        psnr = 10 * np.log10(255.0 ** 2 / mse) if mse > 0 else float("inf")
        if psnr < 30.0:
            fail(f"moving JPEG frame against polyvol render: PSNR {psnr:.1f} dB (< 30)")
        print(f"moving frame: jpeg {moving['width']}x{moving['height']} (scale {moving['scale']}, level "
              f"{moving['level']} of {moving['levels']}, predicted {moving['predicted_ms']:.1f} ms, took "
              f"{moving['frame_ms']:.1f} ms): PSNR {psnr:.1f} dB against polyvol render")
        ActionChains(d).release().perform()
        still = v.wait_still_after(moving["id"] - 1, "the still frame after release")
        if abs(still["camera"]["eye"][0] - first["camera"]["eye"][0]) < 1e-9:
            fail("the drag did not move the camera")
        v.check_still(still, "after orbit")

        # Decimation: the paper's features strategy (N = 4 by default), then N = 6.
        Select(d.find_element(By.ID, "strategy")).select_by_value("features")
        wait_for(d, "window.polyvol.lastState.decimation.buckets === 4", "the features level, N = 4")
        d.execute_script("const b = document.getElementById('buckets'); b.value = '6'; b.dispatchEvent(new Event('change'))")
        state = wait_for(d, "(s => s.decimation.buckets === 6 ? s : null)(window.polyvol.lastState)", "features N = 6")
        still = wait_for(d, f"(f => f && f.still && f.settings === {state['version']} ? f : null)(window.polyvol.lastFrame)",
                         "the still frame of N = 6")
        if abs(still["decimation"] - state["level"]["decimation"]) > 1e-12:
            fail("the frame's decimation is not the level's")
        v.check_still(still, "features N=6")

        # Transfer function: click into the editor to add an opacity point (raises opacity there).
        before = v.js("window.polyvol.lastState.tf_json")
        tf = d.find_element(By.ID, "tf")
        ActionChains(d).move_to_element_with_offset(tf, 20, -40).click().perform()
        state = wait_for(d, f"(s => s.tf_json !== {json.dumps(before)} ? s : null)(window.polyvol.lastState)",
                         "the new transfer function")
        still = wait_for(d, f"(f => f && f.still && f.settings >= {state['version']} ? f : null)(window.polyvol.lastFrame)",
                         "the still frame of the new transfer function")
        v.check_still(still, "edited transfer function")
        n_points = len(json.loads(v.js("window.polyvol.lastState.tf_json"))["opacity"])
        if n_points != 9:
            fail(f"the edited transfer function has {n_points} opacity points, wanted 9")

        d.save_screenshot(os.path.join(args.out, "viewer.png"))
        errors = v.js("window.polyvol.errors")
        if errors:
            fail(f"the page received errors: {errors}")
        print("browser test passed; screenshot", os.path.join(args.out, "viewer.png"))
    finally:
        v.close()


if __name__ == "__main__":
    main()
