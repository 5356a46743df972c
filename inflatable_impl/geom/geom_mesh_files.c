/* geom — mesh part: list of files */
