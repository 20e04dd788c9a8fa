/* Draws every plot from the JSON blocks beside it; marks <body data-plots="ready">. */
(function () {
  "use strict";
  var config = { displaylogo: false, responsive: true,
    modeBarButtonsToRemove: ["sendDataToCloud", "lasso2d", "select2d"] };
  var pending = [];
  var blocks = document.querySelectorAll("script.plot-data");
  for (var i = 0; i < blocks.length; i++) {
    var block = blocks[i];
    var target = document.getElementById(block.getAttribute("data-target"));
    try {
      var figure = JSON.parse(block.textContent);
      pending.push(Plotly.newPlot(target, figure.data, figure.layout, config));
    } catch (error) {
      console.error("plot " + block.getAttribute("data-target") + " failed: " + error);
    }
  }
  Promise.all(pending).then(function () {
    document.body.setAttribute("data-plots", "ready");
  }, function (error) {
    console.error("plotting failed: " + error);
  });
  function resizeAll() {
    var plots = document.querySelectorAll("[data-plot]");
    for (var j = 0; j < plots.length; j++) { Plotly.Plots.resize(plots[j]); }
  }
  window.addEventListener("beforeprint", resizeAll);
  window.addEventListener("afterprint", resizeAll);
})();
