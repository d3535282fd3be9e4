#!/usr/bin/env bash
# The report page in a real browser (Debian's chromium, headless): it loads
# with every image decoded, no console message and no script error, and its
# screenshot is not blank. A deliberately broken copy of the page must fail
# the same checks (so the checks can fail). Missing chromium or matplotlib:
# the test fails, loudly.
# usage: browser_test.sh REPORT/index.html PYTHON3
set -euo pipefail
page=$(realpath "$1")
py=$2
command -v chromium >/dev/null || { echo "FAIL: chromium not found (Debian package chromium, scripts/install-deps.sh)"; exit 1; }
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

browser() {  # browser PROFILE_DIR ARGS...: headless chromium, no network of its own
  local prof=$1
  shift
  chromium --headless --no-sandbox --disable-gpu --disable-background-networking --disable-component-update \
    --disable-sync --no-first-run --user-data-dir="$prof" --enable-logging=stderr --v=0 \
    --virtual-time-budget=5000 "$@"
}

# check PAGE: 0 when the page passes.
check() {
  local page=$1 tag=$2
  local dom="$work/$tag.dom" log="$work/$tag.log"
  browser "$work/profile-$tag" --dump-dom "file://$page" >"$dom" 2>"$log" || { echo "$tag: chromium failed"; return 1; }
  local images
  images=$(grep -o 'data-images="[0-9]*/[0-9]*"' "$dom" | head -n1 | sed 's/.*="\(.*\)"/\1/')
  if [ -z "$images" ]; then echo "$tag: the page's load handler did not run"; return 1; fi
  local loaded=${images%/*} total=${images#*/}
  if [ "$total" -eq 0 ] || [ "$loaded" -ne "$total" ]; then echo "$tag: images decoded $images"; return 1; fi
  if grep -q 'data-errors=' "$dom"; then echo "$tag: script errors: $(grep -o 'data-errors="[^"]*"' "$dom")"; return 1; fi
  if grep -q ':CONSOLE' "$log"; then echo "$tag: console: $(grep ':CONSOLE' "$log" | head -n3)"; return 1; fi
  echo "$tag: $images images, no console message"
}

[ -f "$page" ] || { echo "FAIL: no report page $page"; exit 1; }
check "$page" good || { echo "FAIL: the report page"; exit 1; }

# The negative control: one missing image and one console message.
mkdir "$work/broken"
cp "$(dirname "$page")/"*.png "$work/broken/"
sed 's|</body>|<img src="missing.png" alt="x"><script>console.error("broken");</script></body>|' "$page" >"$work/broken/index.html"
if check "$work/broken/index.html" broken; then echo "FAIL: the broken page passed the checks"; exit 1; fi

# Screenshot: not blank (many colours, a fair share of non-white pixels).
browser "$work/profile-shot" --window-size=1280,2400 --screenshot="$work/shot.png" "file://$page" 2>"$work/shot.log" \
  || { echo "FAIL: screenshot"; exit 1; }
"$py" - "$work/shot.png" <<'PY'
import sys
import numpy as np
import matplotlib.image as mpimg
img = mpimg.imread(sys.argv[1])[:, :, :3]
colours = len(np.unique((img * 255).astype(np.uint8).reshape(-1, 3), axis=0))
ink = float((img.mean(axis=2) < 0.9).mean())
print("screenshot: %dx%d, %d colours, %.1f%% non-white" % (img.shape[1], img.shape[0], colours, 100 * ink))
if colours < 50 or ink < 0.02:
    sys.exit("FAIL: the screenshot is blank")
PY
echo "browser test: PASS"
