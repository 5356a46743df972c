/* linalg — sparse part: list of files */
