#!/usr/bin/env bash
# Rebuilds dist/viewer.js, the bundle that crates/draw (mobman-draw) inlines into animation.html (the Rust
# build needs no Node). Run after changing src/viewer.js or the three version in package.json:
#   cd crates/draw/assets/viewer && ./build.sh
set -euo pipefail
cd "$(dirname "$0")"
npm ci --no-audit --no-fund
mkdir -p dist
# three.js's licence travels inside every animation.html, as a comment at the bundle's head.
version=$(node -p 'JSON.parse(require("fs").readFileSync("node_modules/three/package.json")).version')
banner="/* mobman viewer, bundling three.js $version: $(cat node_modules/three/LICENSE) */"
npx esbuild src/viewer.js --bundle --minify --format=iife --target=es2020 \
  --legal-comments=none --banner:js="$banner" --outfile=dist/viewer.js
# The bundle goes inside a <script> element: no "</script" may appear in it.
if grep -qi '</script' dist/viewer.js; then
  sed -i 's#</script#<\\/script#gI' dist/viewer.js
fi
cp node_modules/three/LICENSE dist/three-LICENSE.txt
echo "dist/viewer.js: $(wc -c < dist/viewer.js) bytes"
