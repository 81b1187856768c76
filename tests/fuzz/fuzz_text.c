/* libFuzzer harness: text to words, as a sentence's text is read: every
 * word of the input (text_next_word) into the buffer size the sentence
 * uses, each folded and counted, and the input itself folded and checked. */
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "notation/text.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char *s = malloc(size + 1), word[128], folded[512], ch[8];
    const char *p;
    int n;

    if (!s)
        return 0;
    memcpy(s, data, size);
    s[size] = '\0';
    text_valid(s);
    text_chars(s);
    text_fold(s, folded, sizeof folded);
    text_collate(s, (int)strlen(s), "мама", 8);
    p = s;
    while ((n = text_next_word(&p, word, sizeof word)) > 0) {
        text_fold(word, folded, sizeof folded);
        text_chars(word);
        for (const char *c = word; (n = text_char(c, ch, sizeof ch)) > 0; c += n)
            ;
    }
    free(s);
    return 0;
}
