/* fuzzypass simulation page, for browsers without JavaScript modules: the page itself is
 * the ES modules under /static/js/ (main.js); this classic script only says why nothing works.
 */
"use strict";
(function () {
  var s = document.getElementById("status");
  if (s) {
    s.textContent = "This page needs a browser with JavaScript modules (ES2020).";
    s.className = "status error";
  }
})();
