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
# installs) when pkg-config finds it, instead of compiling the bundled C sources: about 45 s of
# CPU of every build from nothing. The logs are the same either way (the goldens compare what
# they hold, not their compressed bytes); without libzstd-dev the bundled copy builds as before.
if pkg-config --exists libzstd 2>/dev/null; then
    export ZSTD_SYS_USE_PKG_CONFIG=1
fi
