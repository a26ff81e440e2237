"""armctl-pygame: a planar arm plant over LCM (a driver, like armsim) and a
pygame viewer, after abr_control's PyGame interface (issue 17)."""
