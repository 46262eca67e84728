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
