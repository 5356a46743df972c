/* fab — public part. Included by inflatable.h; do not include directly. */

/* Write curves in the SVG sheet format (mm, viewBox in mm). */
infl_status infl_sheet_svg_write(infl_ctx *ctx, const char *path, const infl_curve_set *curves);
