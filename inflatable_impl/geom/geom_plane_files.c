/* geom — planar part: list of files */
