# mesh tests (tests/geom/test_mesh_memory.c) need a comma LC_NUMERIC locale: de_DE.UTF-8
apt_need locales
if ! locale -a 2>/dev/null | grep -qi '^de_DE\.utf8$'; then
    localedef -i de_DE -f UTF-8 de_DE.UTF-8 || { echo "== ci: cannot generate de_DE.UTF-8" >&2; exit 1; }
fi
