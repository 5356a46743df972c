/* geom — image part: list of files */
