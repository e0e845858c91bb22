/* The book's own script, copied to book/_assets/ by tools/fetch_assets.sh and
   listed in html_js_files (_config.yml).

   MathJax 3 neither breaks nor scrolls a wide displayed equation with a \tag:
   it centres it and the page clips both sides. Once MathJax has typeset the
   page (and on resize), every displayed equation wider than the box that holds
   it is typeset in a smaller font so that it fits. */
(function () {
  "use strict";
  function fit() {
    document.querySelectorAll('mjx-container[display="true"]').forEach(function (c) {
      var box = c.closest("div.math") || c.parentElement;
      c.style.removeProperty("font-size");
      var need = Math.max(box.scrollWidth, c.scrollWidth);
      var math = c.querySelectorAll("mjx-math, mjx-labels");
      if (math.length) {
        var l = Infinity, r = -Infinity;
        math.forEach(function (m) {
          var q = m.getBoundingClientRect();
          l = Math.min(l, q.left);
          r = Math.max(r, q.right);
        });
        need = Math.max(need, r - l);
      }
      var have = box.clientWidth;
      if (need > have) {
        var px = parseFloat(getComputedStyle(c).fontSize) * (have - 4) / need;
        c.style.setProperty("font-size", px.toFixed(2) + "px", "important");
      }
    });
  }
  function start() {
    if (window.MathJax && MathJax.startup && MathJax.startup.promise) {
      MathJax.startup.promise.then(fit);
    } else {
      setTimeout(start, 100);
    }
  }
  window.addEventListener("load", start);
  var timer = null;
  window.addEventListener("resize", function () {
    clearTimeout(timer);
    timer = setTimeout(fit, 150);
  });
})();
