# db/: see DESIGN §2.
