"""Stop with a clear message when SAPIEN finds no rendering device (software Vulkan)."""

import sys

import sapien

summary = sapien.render.get_device_summary()
if "Supported: 1" not in summary:
    sys.exit(
        "acfbt setup: SAPIEN found no rendering device.\n"
        f"{summary}\n"
        "Install Mesa's lavapipe >= 24.3 and libvulkan1 (scripts/install-system.sh does it: "
        "bookworm-backports on Debian 12, main on Debian 13)."
    )
print("render device OK:", summary.splitlines()[0].strip())
