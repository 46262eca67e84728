# The step helper of scripts/test.sh and scripts/lint.sh (sourced): `step "NAME"` prints the
# step's heading and the time the one before it took; `started` is when the script began.
started=$SECONDS
last=$SECONDS
step() {
    if [ -n "${current:-}" ]; then
        printf '    (%s: %d s)\n' "$current" $((SECONDS - last))
    fi
    current="$*"
    last=$SECONDS
    printf '\n==> %s\n' "$*"
}

# MCAP's zstd compression from the system's libzstd (Debian's libzstd-dev, which .ci/run
# installs) when pkg-config finds its static library, instead of compiling the bundled C
# sources: about 45 s of CPU of every build from nothing. Linked statically, as the bundled copy
# is (the Python wheel bundles no shared library): pkg-config links a library under /usr only
# dynamically, so a copy of libzstd.a and its .pc file in target/ is what zstd-sys is pointed
# at. The logs are the same either way (the goldens compare what they hold, not their
# compressed bytes); without libzstd-dev the bundled copy builds as before.
zstd_a=$(cc -print-file-name=libzstd.a 2>/dev/null || true)
zstd_pc=$(pkg-config --variable=pcfiledir libzstd 2>/dev/null || true)
if [ -f "$zstd_a" ] && [ -f "$zstd_pc/libzstd.pc" ]; then
    zstd_dir=$PWD/target/system-zstd
    mkdir -p "$zstd_dir"
    cp -p "$zstd_a" "$zstd_dir/"
    sed -e "s|^libdir=.*|libdir=$zstd_dir|" "$zstd_pc/libzstd.pc" >"$zstd_dir/libzstd.pc"
    export PKG_CONFIG_PATH="$zstd_dir${PKG_CONFIG_PATH:+:$PKG_CONFIG_PATH}"
    export ZSTD_SYS_USE_PKG_CONFIG=1
fi
