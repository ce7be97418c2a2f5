#!/usr/bin/env bash
# Runs every rotafold-cli command on the bundled examples and writes what each printed and wrote
# into one folder, so that a refactoring can be checked to change nothing:
#
#   tools/cli-snapshot.sh build/dev/app/rotafold-cli /tmp/before
#   ... change the code, rebuild ...
#   tools/cli-snapshot.sh build/dev/app/rotafold-cli /tmp/after
#   diff -r /tmp/before /tmp/after
#
# Only what is measured by the clock is masked (evaluate's "(0.123 s)", optimize-pose's "ms"
# column, optimize-motion's seconds) and the PDF's creation date; everything else must be byte-identical. The animation
# exports need a display (run under xvfb-run -a).
set -euo pipefail
cli=$(realpath "$1")
out=$2
here=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$out"
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# The clock's numbers, masked.
mask() {
    sed -E -e 's/\([0-9]+\.[0-9]+ s\)/(T s)/' \
        -e 's/^([0-9]+ .*[0-9]) +[0-9]+\.[0-9]  ([A-Za-z].* \/ .*)$/\1 T  \2/' \
        -e 's/ in [0-9]+(\.[0-9]+)? s([,;)]|$)/ in T s\2/g' -e 's/; [0-9]+(\.[0-9]+)? s;/; T s;/g'
}

# run NAME ARGS...: stdout, stderr (masked) and the exit code of one command.
run() {
    local name=$1
    shift
    local rc=0
    (cd "$work" && "$cli" "$@") >"$out/$name.out" 2>"$out/$name.err" || rc=$?
    mask <"$out/$name.out" >"$out/$name.out.masked" && mv "$out/$name.out.masked" "$out/$name.out"
    echo "$rc" >"$out/$name.rc"
}

# keep NAME: moves what the last command wrote in the work folder into the snapshot.
keep() {
    local name=$1
    for file in "$work"/*; do
        [ -e "$file" ] || continue
        case "$file" in
            *.rfold.in) continue ;;
        esac
        local base
        base=$(basename "$file")
        if [[ $base == *.pdf ]]; then
            # Qt writes the time of writing into the PDF.
            sed -E -e 's/CreationDate \(D:[0-9+Z'"'"'-]+\)/CreationDate (D:T)/' "$file" \
                >"$out/$name.$base"
            rm "$file"
        else
            mv "$file" "$out/$name.$base"
        fi
    done
}

run help --help
run version --version
run no-command
run unknown-option info x.rfold --bogus
for example in "$here"/resources/examples/*.rfold "$here"/tests/data/origami-sphere-6-handmade.rfold; do
    e=$(basename "$example" .rfold)
    cp "$example" "$work/$e.rfold.in"
    run "$e.info" info "$e.rfold.in"
    run "$e.evaluate" evaluate "$e.rfold.in"
    run "$e.evaluate-json" evaluate "$e.rfold.in" --json
    run "$e.evaluate-keys-detail" evaluate "$e.rfold.in" --frames keys --detail
    run "$e.evaluate-frame-json-detail" evaluate "$e.rfold.in" --frame 7 --json --detail --samples 81
    run "$e.evaluate-contact" evaluate "$e.rfold.in" --frames keys --contact-tolerance 0.01 --gap-samples 60
    run "$e.optimize-pose" optimize-pose "$e.rfold.in" -o pose.rfold
    keep "$e.optimize-pose"
    run "$e.optimize-pose-apex" optimize-pose "$e.rfold.in" --frame 1 --apex-on-axis --material-gap -o pose.rfold
    keep "$e.optimize-pose-apex"
    run "$e.add-keyframe" add-keyframe "$e.rfold.in" --frame 9 -o added.rfold
    keep "$e.add-keyframe"
    run "$e.add-keyframe-key" add-keyframe "$e.rfold.in" --frame 0 -o added.rfold
    keep "$e.add-keyframe-key"
    for format in fold obj ply stl gltf glb; do
        run "$e.export-$format" export "$e.rfold.in" -o "out.$format"
        keep "$e.export-$format"
    done
    run "$e.export-fold-all" export "$e.rfold.in" -o all.fold --frames all
    keep "$e.export-fold-all"
    run "$e.export-fold-allframes" export "$e.rfold.in" -o all.fold --all-frames --samples 41
    keep "$e.export-fold-allframes"
    run "$e.export-obj-frame" export "$e.rfold.in" -o frame.obj --frame 11
    keep "$e.export-obj-frame"
    run "$e.export-svg" export "$e.rfold.in" -o cp.svg --rulings --style dashes --page A3 --landscape
    keep "$e.export-svg"
    run "$e.export-pdf" export "$e.rfold.in" -o cp.pdf --page fit --margin 5 --overlap 3
    keep "$e.export-pdf"
    run "$e.export-metrics" export "$e.rfold.in" -o m.csv --format metrics-csv
    keep "$e.export-metrics"
    run "$e.export-parameters" export "$e.rfold.in" -o p.csv --format parameters-csv
    keep "$e.export-parameters"
    run "$e.export-chart-svg" export "$e.rfold.in" -o c.svg --format chart-svg --size 200x100
    keep "$e.export-chart-svg"
    run "$e.export-chart-png" export "$e.rfold.in" -o c.png --format chart-png --dpi 100
    keep "$e.export-chart-png"
    run "$e.export-png" export "$e.rfold.in" -o anim.png --format png --frames keys --resolution 320x240
    keep "$e.export-png"
    run "$e.export-gif" export "$e.rfold.in" -o anim.gif --frames keys --resolution 160x120 --fps 4
    keep "$e.export-gif"
    run "$e.export-fold-import" info "$out/$e.export-fold-all.all.fold"
    # Usage errors.
    run "$e.bad-frames" export "$e.rfold.in" -o a.fold --frames some
    run "$e.bad-frame" evaluate "$e.rfold.in" --frame 999
    run "$e.frame-and-frames" evaluate "$e.rfold.in" --frame 1 --frames all
    run "$e.no-output" export "$e.rfold.in"
    run "$e.png-ambiguous" export "$e.rfold.in" -o a.png
    run "$e.not-key" optimize-pose "$e.rfold.in" --frame 5 -o x.rfold
    keep "$e.not-key"
    rm -f "$work/$e.rfold.in"
done
# Motion generation (slow: about ten seconds per design).
for example in "$here"/resources/examples/*.rfold; do
    e=$(basename "$example" .rfold)
    cp "$example" "$work/$e.rfold.in"
    run "$e.optimize-motion" optimize-motion "$e.rfold.in" -o gen.rfold
    keep "$e.optimize-motion"
    rm -f "$work/$e.rfold.in"
done
cp "$here/resources/examples/lamp-shade-5.rfold" "$work/lamp.rfold.in"
run lamp.optimize-motion-options optimize-motion lamp.rfold.in --tolerance 0.3 --max-tolerance 1.2 \
    --max-key-frames 4 --evaluations 300 --material-gap --keep-final-fold --contact-tolerance 0.05 -o gen.rfold
keep lamp.optimize-motion-options
echo "snapshot in $out: $(find "$out" -type f | wc -l) files"
