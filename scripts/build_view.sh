#!/usr/bin/env bash
# Rebuilds assets/view/viewer.min.js, the JavaScript `biped-cosim view` embeds in walk.html: the viewer
# (assets/view/src/viewer.js) and the parts of three.js it imports, tree-shaken and minified by esbuild into one
# IIFE. Needs npm and the network; the Rust build and the tests do not (the bundle is checked in).
# The versions are pinned here and written into assets/view/VERSIONS.
set -euo pipefail
cd "$(dirname "$0")/.."
THREE=0.187.0
ESBUILD=0.28.2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cp assets/view/src/viewer.js "$work/"
(cd "$work" && npm init -y >/dev/null && npm install --silent --no-audit --no-fund "three@$THREE" "esbuild@$ESBUILD" >/dev/null)
"$work/node_modules/.bin/esbuild" "$work/viewer.js" --bundle --minify --format=iife --target=es2020 \
    --legal-comments=none --outfile=assets/view/viewer.min.js
cp "$work/node_modules/three/LICENSE" assets/view/LICENSE-three.txt
printf 'three %s (MIT, LICENSE-three.txt)\nesbuild %s (bundler, not shipped)\n' "$THREE" "$ESBUILD" > assets/view/VERSIONS
if grep -qi '</script' assets/view/viewer.min.js; then
    echo "build_view: the bundle contains </script and cannot be inlined" >&2
    exit 1
fi
ls -l assets/view/viewer.min.js
