#!/usr/bin/env bash
# `meson install --destdir` gives a working application: the programs, the
# schema (which compiles), the desktop entry and metainfo (which validate),
# the icon and the Italian catalogue land where the desktop looks, and the
# installed `armdyn --version` runs with the installed schema.
# usage: check-install.sh BUILD_ROOT PREFIX DATADIR
set -uo pipefail
build=$1 prefix=$2 datadir=$3
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
meson install -C "$build" --destdir "$tmp" --no-rebuild --quiet >"$tmp/log" 2>&1 ||
  { echo "FAIL: meson install"; cat "$tmp/log"; exit 1; }
root=$tmp$prefix
share=$root/$datadir
for f in bin/armdyn bin/armdyn-cli; do
  [ -x "$root/$f" ] || { echo "FAIL: $f not installed"; exit 1; }
done
for f in applications/org.armdyn.ArmDyn.desktop metainfo/org.armdyn.ArmDyn.metainfo.xml \
         glib-2.0/schemas/org.armdyn.ArmDyn.gschema.xml \
         icons/hicolor/scalable/apps/org.armdyn.ArmDyn.svg locale/it/LC_MESSAGES/armdyn.mo; do
  [ -s "$share/$f" ] || { echo "FAIL: $datadir/$f not installed"; exit 1; }
done
desktop-file-validate "$share/applications/org.armdyn.ArmDyn.desktop" || exit 1
appstream-util validate-relax --nonet "$share/metainfo/org.armdyn.ArmDyn.metainfo.xml" >/dev/null || exit 1
glib-compile-schemas --strict "$share/glib-2.0/schemas" || { echo "FAIL: schema"; exit 1; }
out=$(GSETTINGS_SCHEMA_DIR="$share/glib-2.0/schemas" "$root/bin/armdyn" --version) ||
  { echo "FAIL: the installed armdyn did not run"; exit 1; }
case "$out" in "armdyn "*) ;; *) echo "FAIL: armdyn --version printed '$out'"; exit 1;; esac
grep -q '^Name\[it\]=' "$share/applications/org.armdyn.ArmDyn.desktop" ||
  { echo "FAIL: the desktop entry has no Italian name"; exit 1; }
echo "ok: installed under $prefix, $out"
