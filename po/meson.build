# po/: gettext catalogues (English source strings; Italian first).
i18n = import('i18n')
i18n.gettext(meson.project_name(), preset: 'glib')

# app-shell: the Italian catalogue compiles and covers every string
# (tests/ui/check-translations.sh).
