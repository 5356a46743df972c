/* design — public part. Included by inflatable.h; do not include directly. */
