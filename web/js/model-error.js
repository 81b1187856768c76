/**
 * What the page cannot show of an avatar's model: a code the page's
 * strings word (err.model_*, errors.js), the values they name, and an
 * English message for logs and tests.
 */
export class ModelError extends Error {
  /**
   * @param {string} code e.g. 'model_extension'
   * @param {Record<string, string|number>} params
   * @param {string} message
   */
  constructor(code, params, message) {
    super(message);
    this.code = code;
    this.params = params;
  }
}
