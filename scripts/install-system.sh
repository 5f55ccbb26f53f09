#!/usr/bin/env bash
# System packages acfbt needs: Mesa's lavapipe >= 24.3 (software Vulkan for SAPIEN), the
# Vulkan loader, graphviz (tree rendering), chromium (the run report's browser tests) and
# python3-venv. Debian 12 takes Mesa from
# bookworm-backports (its own 22.3 lacks features SAPIEN needs); Debian 13 from main.
# Idempotent: does nothing when everything is already there.
set -euo pipefail

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

mesa_ok() {
  local v
  v=$(dpkg-query -W -f='${Version}' mesa-vulkan-drivers 2>/dev/null || true)
  [ -n "$v" ] && dpkg --compare-versions "$v" ge 24.3
}
have() { dpkg-query -W -f='${Status}' "$1" 2>/dev/null | grep -q "install ok installed"; }

if mesa_ok && have libvulkan1 && have graphviz && have chromium && python3 -c "import ensurepip" 2>/dev/null; then
  exit 0
fi

. /etc/os-release
export DEBIAN_FRONTEND=noninteractive
case "${VERSION_CODENAME:-}" in
  bookworm)
    if ! grep -rqs "bookworm-backports" /etc/apt/sources.list /etc/apt/sources.list.d/; then
      # the same mirror as the existing bookworm entry
      mirror=$(grep -rhs "^URIs:" /etc/apt/sources.list.d/*.sources | grep -v security | head -n1 | awk '{print $2}')
      if [ -z "$mirror" ]; then
        mirror=$(grep -hs "^deb " /etc/apt/sources.list | grep -v security | head -n1 | awk '{print $2}')
      fi
      if [ -z "$mirror" ]; then echo "install-system: cannot find the Debian mirror in apt's sources" >&2; exit 1; fi
      printf 'Types: deb\nURIs: %s\nSuites: bookworm-backports\nComponents: main\nSigned-By: /usr/share/keyrings/debian-archive-keyring.gpg\n' "$mirror" \
        | $SUDO tee /etc/apt/sources.list.d/acfbt-backports.sources >/dev/null
    fi
    $SUDO apt-get update -q
    $SUDO apt-get install -y -q -t bookworm-backports mesa-vulkan-drivers libvulkan1
    ;;
  *)
    $SUDO apt-get update -q
    $SUDO apt-get install -y -q mesa-vulkan-drivers libvulkan1
    ;;
esac
$SUDO apt-get install -y -q graphviz chromium python3-venv
if ! mesa_ok; then
  echo "install-system: mesa-vulkan-drivers >= 24.3 is required (SAPIEN needs lavapipe features); installed: $(dpkg-query -W -f='${Version}' mesa-vulkan-drivers)" >&2
  exit 1
fi
