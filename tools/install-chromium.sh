#!/usr/bin/env bash
# Installs what tests/report_browser_test.cpp drives the compare report with: headless
# Chromium (Debian 12 `chromium`, with fonts-liberation, a recommendation of it, for the text
# of the screenshot) and python3 for tests/browser/check_report.py.
#   tools/install-chromium.sh      idempotent; returns at once when both are installed
# Exits non-zero, with a message, where they cannot be installed (not root and no password-
# less sudo, no apt-get, no package mirror); the browser test then skips.
set -euo pipefail

packages=(chromium fonts-liberation python3)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
[ ${#missing[@]} -eq 0 ] && exit 0

if ! command -v apt-get >/dev/null; then
  echo "adaptrace install-chromium: no apt-get; install ${missing[*]} by hand" >&2
  exit 1
fi
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then
  if ! sudo -n true 2>/dev/null; then
    echo "adaptrace install-chromium: not root and no password-less sudo; cannot install" \
      "${missing[*]}" >&2
    exit 1
  fi
  sudo_cmd=(sudo -n)
fi
echo "adaptrace install-chromium: installing ${missing[*]}" >&2
# Waits for another apt (e.g. tools/setup.sh in a parallel job) rather than failing on its lock.
apt=(apt-get -o DPkg::Lock::Timeout=120 -y -qq)
"${sudo_cmd[@]}" "${apt[@]}" update >&2
DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" "${apt[@]}" install --no-install-recommends \
  "${missing[@]}" >&2
