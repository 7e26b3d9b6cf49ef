#!/usr/bin/env bash
# Installs every Debian 12 package the project needs (apt-get; root or sudo).
source "$(dirname "$0")/common.sh"
ensure_deps
echo "All dependencies are installed."
