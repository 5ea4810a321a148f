# ui/: see DESIGN §2.
