"""Pseudo-arclength continuation of any problem F(y) = 0, y one unknown more than F (:mod:`.core`)."""
