#!/usr/bin/env bash
# Builds Mesa 22.3.6's standalone shader compilers for the two mobile GPU families shgen counts
# its cost on: ir3_compiler (freedreno: Adreno) and bifrost_compiler (panfrost: Mali Bifrost and
# Valhall), from Debian's own source package, with shgen's patch (shgen/toolchain/mesa-22.3.6.patch,
# its header says why), into the user's cache. Once per machine: the folder is named by the Mesa
# version and the patch's digest, and a second run finds it and does nothing.
#
#     bash scripts/setup.sh --mobile-compilers      (setup runs this itself)
#
# Exit 0: the compilers are there. Exit 2: they could not be built; one line says why, and the
# build log is kept.
set -euo pipefail
cd "$(dirname "$0")/.."

mesa_version=22.3.6
debian_version=22.3.6-1+deb12u2
patch_file=shgen/toolchain/mesa-$mesa_version.patch
# shgen/toolchain/mobile.py names the same folder: keep the two in step.
if [ ! -f "$patch_file" ]; then
    echo "setup: Mesa's mobile compilers were not built: $patch_file is missing" >&2
    exit 2
fi
digest=$(sha256sum "$patch_file" | cut -c1-16)
# The XDG rule shgen/userdirs.py follows: a relative XDG_CACHE_HOME is ignored.
case "${XDG_CACHE_HOME:-}" in
    /*) cache_base=$XDG_CACHE_HOME ;;
    *) cache_base=$HOME/.cache ;;
esac
target=$cache_base/shgen/mesa-$mesa_version-$digest

# Built already, and usable (shgen refuses a tool in a folder others may write: then build anew).
writable_by_others() { [ -n "$(find "$1" -maxdepth 0 -perm /022 2>/dev/null)" ]; }
if [ -x "$target/ir3_compiler" ] && [ -x "$target/bifrost_compiler" ] && ! writable_by_others "$target" \
    && ! writable_by_others "$target/ir3_compiler" && ! writable_by_others "$target/bifrost_compiler"; then
    exit 0
fi

log=$(mktemp -t shgen-mesa-build.XXXXXX.log)
fail() {
    echo "setup: Mesa's mobile compilers were not built: $1 (log: $log)" >&2
    exit 2
}

build_packages=(dpkg-dev patch meson ninja-build pkg-config python3-mako flex bison libdrm-dev libexpat1-dev zlib1g-dev libzstd-dev)
missing=()
for package in "${build_packages[@]}"; do
    dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed" || missing+=("$package")
done

as_root() {
    if [ "$(id -u)" -eq 0 ]; then "$@"; elif command -v sudo >/dev/null 2>&1; then sudo "$@"; else return 1; fi
}

# apt-get source needs a deb-src entry. It is derived from the machine's own Debian sources
# (the same URIs, suites, components and keys, with Types: deb-src), in a file of its own, so
# nothing here names a mirror.
source_list=/etc/apt/sources.list.d/shgen-deb-src.sources
if ! apt-cache showsrc "mesa=$debian_version" 2>/dev/null | grep -q "^Version: $debian_version\$"; then
    if [ ! -f "$source_list" ]; then
        entries=$(/usr/bin/python3 scripts/deb_src_entries.py) || fail "no Debian sources file to derive a deb-src entry from"
        printf '%s\n' "$entries" | as_root tee "$source_list" >/dev/null || fail "writing $source_list needs root"
    fi
    as_root apt-get update -q >>"$log" 2>&1 || fail "apt-get update failed"
fi
if [ ${#missing[@]} -gt 0 ]; then
    echo "setup: installing Mesa's build dependencies: ${missing[*]}"
    as_root env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "${missing[@]}" >>"$log" 2>&1 \
        || fail "installing ${missing[*]} failed (run as root, or: sudo apt-get install ${missing[*]})"
fi

work=$(mktemp -d -t shgen-mesa.XXXXXX)
staging=$target.partial.$$
trap 'rm -rf "$work" "$staging"' EXIT
echo "setup: building Mesa $mesa_version's ir3_compiler and bifrost_compiler (once per machine, a few minutes)"
(cd "$work" && apt-get source -q --download-only "mesa=$debian_version") >>"$log" 2>&1 \
    || fail "apt-get source mesa=$debian_version failed"
dpkg-source -x "$work/mesa_$debian_version.dsc" "$work/mesa" >>"$log" 2>&1 || fail "unpacking the source package failed"
patch -d "$work/mesa" -p1 --forward <"$patch_file" >>"$log" 2>&1 || fail "$patch_file does not apply"

# Meson's generators need a python3 with mako: Debian's own, ahead of any other on PATH.
export PATH=/usr/bin:$PATH
(
    cd "$work/mesa"
    meson setup "$work/build" --wrap-mode=nodownload --buildtype=release \
        -Dgallium-drivers=freedreno,panfrost -Dvulkan-drivers= -Dtools=freedreno,panfrost \
        -Dllvm=disabled -Dglx=disabled -Degl=disabled -Dgbm=disabled -Dplatforms= \
        -Dgles1=disabled -Dgles2=disabled -Dopengl=false -Dshared-glapi=disabled \
        -Dvalgrind=disabled -Dlibunwind=disabled -Dzstd=enabled
) >>"$log" 2>&1 || fail "meson setup failed"
ninja -C "$work/build" src/gallium/drivers/freedreno/ir3_compiler src/panfrost/bifrost_compiler >>"$log" 2>&1 \
    || fail "ninja failed"

# Modes set outright, whatever the umask: shgen runs the tools only from a folder that no one
# else may write.
install -d -m 0755 "$cache_base/shgen" "$staging" || fail "cannot create $staging"
install -m 0755 "$work/build/src/gallium/drivers/freedreno/ir3_compiler" "$staging/ir3_compiler" \
    && install -m 0755 "$work/build/src/panfrost/bifrost_compiler" "$staging/bifrost_compiler" \
    || fail "cannot copy the tools into $staging"
# A smoke test: each tool compiles a trivial pair and prints the summary shgen reads.
printf '#version 300 es\nin highp vec4 p;\nvoid main() { gl_Position = p; }\n' >"$work/smoke.vert"
printf '#version 300 es\nprecision highp float;\nuniform vec4 u;\nout vec4 c;\nvoid main() { c = u * 0.5; }\n' >"$work/smoke.frag"
adreno=$(cd "$work" && "$staging/ir3_compiler" -g 630 smoke.vert smoke.frag 2>&1) || true
grep -q '^; FRAG prog' <<<"$adreno" || fail "the built ir3_compiler does not compile a trivial shader"
mali=$(cd "$work" && BIFROST_MESA_DEBUG=shaderdb "$staging/bifrost_compiler" --gpu=G57 compile smoke.vert smoke.frag 2>&1) || true
grep -q '^SHADER-DB: MESA_SHADER_FRAGMENT' <<<"$mali" || fail "the built bifrost_compiler does not compile a trivial shader"
rm -rf "$target" && mv "$staging" "$target" || fail "cannot move the tools into $target"
rm -f "$log"
echo "setup: Mesa's mobile compilers are in $target"
