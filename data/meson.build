# data/: see DESIGN §2.
# calibrate-reconstruct: calibration cube definitions
install_data('cubes/cube-1m.csv', install_dir: get_option('datadir') / meson.project_name() / 'cubes')
