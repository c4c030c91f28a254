# Sourced by the scripts: install_debian_packages WHO WHY PACKAGE FILE ...
# installs each Debian PACKAGE whose FILE (one that shows it is installed)
# is missing, saying so on standard error as WHO, for WHY.
install_debian_packages() {
  local who=$1 why=$2
  shift 2
  local missing=()
  while [ $# -ge 2 ]; do
    [ -e "$2" ] || missing+=("$1")
    shift 2
  done
  [ ${#missing[@]} -gt 0 ] || return 0
  echo "$who: installing Debian packages ($why): ${missing[*]}" >&2
  local sudo=""
  if [ "$(id -u)" -ne 0 ]; then
    command -v sudo >/dev/null 2>&1 || { echo "$who: need root (or sudo) to install ${missing[*]}" >&2; exit 1; }
    sudo=sudo
  fi
  $sudo apt-get update -qq >&2
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}" >&2
}
