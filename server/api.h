/* api: the /api/v1 routes. Parses requests, reads the store, builds JSON
 * and cached blobs. Runs on every worker thread at once; each thread gets
 * its own database connection. */
#ifndef ZHEST_API_H
#define ZHEST_API_H

#include "net/http.h"

struct api;

/* Opens (creating, migrating and seeding on first start) the database at
 * db_path using the SQL under schema_dir, loads the hunspell dictionary
 * dict (.aff and .dic: morph.h; without it, which the log and /health say,
 * words are looked up only as written) and prepares the cached avatar
 * responses. On success *out is owned by the caller (free with api_free).
 * Returns 0 or a negative error code; err gets a message on failure. */
int api_open(const char *db_path, const char *schema_dir, const char *dict, struct api **out,
             char *err, size_t errlen);

/* The handler for every request under /api/ (an http_handler). */
void api_handle(void *api, const struct http_request *req, struct http_reply *rep);

void api_free(struct api *a);

#endif
