// Loaded first by every page: errors and console.error calls are kept in window.__errors, so a
// browser test (and a curious reader) can see what went wrong without a devtools window.
(function () {
  'use strict';
  window.__errors = [];
  window.addEventListener('error', function (e) {
    window.__errors.push(e.message ? e.message + ' at ' + (e.filename || '') + ':' + (e.lineno || 0)
      : 'failed to load ' + ((e.target && (e.target.src || e.target.href)) || 'a resource'));
  }, true);
  window.addEventListener('unhandledrejection', function (e) {
    window.__errors.push('unhandled rejection: ' + e.reason);
  });
  var consoleError = console.error;
  console.error = function () {
    window.__errors.push(Array.prototype.join.call(arguments, ' '));
    return consoleError.apply(console, arguments);
  };
})();
