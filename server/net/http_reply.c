/* http_reply: handlers' answers (see http_reply.h). */
#include "net/http_reply.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

/* Empties rep of any body or blob it held. */
void http_reply_clear(struct http_reply *rep)
{
    free(rep->body);
    rep->body = NULL;
    rep->len = 0;
    blob_unref(rep->blob);
    rep->blob = NULL;
}

int http_reply_json(struct http_reply *rep, int status, json_t *json)
{
    char *text = json ? json_dumps(json, JSON_COMPACT | JSON_REAL_PRECISION(7)) : NULL;

    json_decref(json);
    if (!text)
        return -ENOMEM;
    http_reply_clear(rep);
    rep->status = status;
    rep->content_type = HTTP_REPLY_JSON_TYPE;
    rep->body = text;
    rep->len = strlen(text);
    return 0;
}

int http_reply_error(struct http_reply *rep, int status, const char *code, const char *message,
                     const char *field)
{
    json_t *err = json_pack("{s:s, s:s}", "code", code, "message", message ? message : code);

    if (err && field && json_object_set_new(err, "field", json_string(field)) < 0) {
        json_decref(err);
        err = NULL;
    }
    return http_reply_json(rep, status, err ? json_pack("{s:o}", "error", err) : NULL);
}
