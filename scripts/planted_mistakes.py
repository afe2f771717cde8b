#!/usr/bin/python3
# SPDX-License-Identifier: MIT
"""Issue 20's planted mistakes, one at a time: each is applied to the sources of TREE (a clone
of this repository with a Release build in TREE/build, e.g. from `scripts/dev.sh main` there;
never this working tree), the tests that should catch it rebuilt and run, and the source put
back. Prints KILLED (by which tests) or SURVIVED per mistake.

    git clone . /tmp/plant && (cd /tmp/plant && scripts/dev.sh main)
    /usr/bin/python3 scripts/planted_mistakes.py /tmp/plant [NAME-SUBSTRING...]
"""
import os, subprocess, sys, time
if len(sys.argv) < 2 or not os.path.isdir(os.path.join(sys.argv[1], "build")):
    sys.exit(__doc__)
ROOT = os.path.abspath(sys.argv[1])
if os.path.samefile(ROOT, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")):
    sys.exit("planted_mistakes.py edits sources: give it a clone, not this tree")
B = ROOT + "/build"
TESTS = ["test_mutants_planted", "test_render_reference", "test_metric_xray_error", "test_render_cli", "test_decimate_cli", "test_render_integration"]
M = [
 ("early termination 0.7", "render/include/polyvol/render/renderer.hpp", "double termination_opacity = 0.998;", "double termination_opacity = 0.7;"),
 ("perspective correction removed", "render/src/composite.cpp", "scale = std::sqrt(1.0 + u * u + v * v);", "scale = 1.0 + 0.0 * (u + v);"),
 ("rms_difference returns 0", "render/src/image.cpp", "double rms_difference(const Image& a, const Image& b) {", "double rms_difference(const Image& a, const Image& b) {\n    if (a.width >= 0) return 0.0;"),
 ("SSIM C2 wrong", "render/src/xray_error.cpp", "c2 = 0.03 * 0.03;", "c2 = 0.01 * 0.01;"),
 ("SSIM window radius 3", "render/src/xray_error.cpp", "constexpr int radius = 5;", "constexpr int radius = 3;"),
 ("metric views mirrored", "render/src/xray_error.cpp", "const glm::dvec3 d = direction / len;", "const glm::dvec3 d = -direction / len;"),
 ("metric views zoom 2", "render/src/xray_error.cpp", "return orbit_camera(bounds, az, el, 1.0, size, size);", "return orbit_camera(bounds, az, el, 2.0, size, size);"),
 ("decimate --out removed faces", "pipeline/src/level.cpp", "if (!level.masks[g].face_active[f]) continue;", "if (level.masks[g].face_active[f]) continue;"),
 ("PNG red/blue swapped", "render/src/image.cpp", "std::lround(std::clamp(image.rgba[4 * i + c], 0.0f, 1.0f) * 255.0f));", "std::lround(std::clamp(image.rgba[4 * i + (2 - c)], 0.0f, 1.0f) * 255.0f));"),
 ("black x-ray PNG", "render/src/image.cpp", "v[i] = static_cast<std::uint8_t>(std::lround(std::clamp(image.value[i] * inv, 0.0, 1.0) * 255.0));", "v[i] = 0;"),
 ("--view swapped", "cli/cmd_render.cpp", "request.camera.azimuth = a.view[0];\n    request.camera.elevation = a.view[1];", "request.camera.azimuth = a.view[1];\n    request.camera.elevation = a.view[0];"),
 ("--zoom ignored", "cli/cmd_render.cpp", "request.camera.zoom = a.zoom;", ""),
 ("--orbit ignored", "cli/cmd_render.cpp", "request.orbit = a.orbit;", ""),
 ("--overlap ignored", "cli/cmd_render.cpp", "request.options.overlap = parse_overlap_rule(a.overlap);", "(void)parse_overlap_rule(a.overlap);"),
 ("--background ignored", "cli/cmd_render.cpp", "if (!a.background.empty()) request.options.background = vec3_of(a.background, \"--background\");", "if (!a.background.empty()) (void)vec3_of(a.background, \"--background\");"),
]
def sh(c, **k): return subprocess.run(c, shell=True, capture_output=True, text=True, **k)
only = sys.argv[2:]
for name, path, old, new in M:
    if only and not any(o in name for o in only): continue
    f = f"{ROOT}/{path}"
    s = open(f).read()
    if old not in s:
        print(f"{name}: NOT APPLICABLE (text not found)"); continue
    open(f, "w").write(s.replace(old, new, 1))
    t0 = time.time()
    b = sh(f"cd {B} && ninja polyvol {' '.join(TESTS)}")
    if b.returncode != 0:
        print(f"{name}: STILLBORN\n{b.stdout[-800:]}")
    else:
        killed = []
        for t in TESTS:
            r = sh(f"cd {B} && ./tests/{t} --gtest_brief=1", timeout=600)
            if r.returncode != 0:
                failed = [l.strip() for l in r.stdout.splitlines() if l.startswith("[  FAILED  ]") and "tests," not in l]
                killed += failed[:3] or [t]
        print(f"{name}: {'KILLED by ' + '; '.join(killed[:4]) if killed else 'SURVIVED'} ({time.time()-t0:.0f} s)", flush=True)
    open(f, "w").write(s)
sh(f"cd {B} && ninja polyvol {' '.join(TESTS)}")
