# po/: see DESIGN §2.
