// The report page's script: the table's sorting and filters, then plotly (inlined, gzip and
// base64, unpacked here with the browser's DecompressionStream: no network), then the figures,
// each drawn when its section is first opened. window.report holds the state the tests read:
// ready (every open figure drawn), plots (figure id -> plotly div), error, ms (milliseconds
// from navigation to: the table ready, plotly loaded, the open figures drawn).
(function () {
  "use strict";
  const state = (window.report = { ready: false, plots: {}, error: null, ms: {} });
  const mark = (name) => (state.ms[name] = Math.round(performance.now()));
  const data = JSON.parse(document.getElementById("report-data").textContent);

  function setupTable() {
    const table = document.getElementById("rows");
    if (!table) return;
    const body = table.tBodies[0];
    const rows = Array.from(body.rows);
    const shown = document.getElementById("shown");
    const filters = Array.from(document.querySelectorAll("select[data-filter]"));
    function applyFilters() {
      let n = 0;
      for (const tr of rows) {
        const ok = filters.every((f) => !f.value || tr.dataset[f.dataset.filter] === f.value);
        tr.hidden = !ok;
        if (ok) n += 1;
      }
      shown.textContent = n + " of " + rows.length + " rows shown";
    }
    filters.forEach((f) => f.addEventListener("change", applyFilters));
    const heads = Array.from(table.tHead.rows[0].cells);
    heads.forEach((th, col) => {
      th.addEventListener("click", () => {
        const down = th.dataset.sort === "asc";
        heads.forEach((h) => delete h.dataset.sort);
        th.dataset.sort = down ? "desc" : "asc";
        const key = (tr) => JSON.parse(tr.cells[col].dataset.v);
        const sorted = rows.slice().sort((a, b) => {
          const x = key(a), y = key(b);
          if (x === null || y === null) return (x === null) - (y === null);
          const c = x < y ? -1 : x > y ? 1 : 0;
          return down ? -c : c;
        });
        sorted.forEach((tr) => body.appendChild(tr));
      });
    });
    rows.forEach((tr) => Array.from(tr.cells).forEach((td) => (td.title = td.dataset.v)));
    applyFilters();
  }

  async function loadPlotly() {
    const packed = atob(document.getElementById("plotly-gz").textContent.trim());
    const bytes = new Uint8Array(packed.length);
    for (let i = 0; i < packed.length; i += 1) bytes[i] = packed.charCodeAt(i);
    const stream = new Blob([bytes]).stream().pipeThrough(new DecompressionStream("gzip"));
    const code = await new Response(stream).text();
    mark("unpacked");
    const script = document.createElement("script");
    script.textContent = code;
    document.head.appendChild(script);
  }

  function render(div) {
    if (div.dataset.drawn) return Promise.resolve();
    div.dataset.drawn = "1";
    const fig = data.figures[div.dataset.fig];
    state.plots[div.dataset.fig] = div;
    return window.Plotly.newPlot(div, fig.data, fig.layout, { responsive: true, displaylogo: false });
  }

  async function main() {
    setupTable();
    mark("table");
    if (!Object.keys(data.figures).length) {
      state.ready = true;
      return;
    }
    if (typeof DecompressionStream === "undefined") {
      throw new Error("this browser has no DecompressionStream: the figures need a browser of 2023 or later");
    }
    await loadPlotly();
    mark("plotly");
    document.querySelectorAll("details").forEach((d) =>
      d.addEventListener("toggle", () => {
        if (d.open) d.querySelectorAll(".plot").forEach(render);
      })
    );
    const open = Array.from(document.querySelectorAll(".plot")).filter(
      (div) => !div.closest("details") || div.closest("details").open
    );
    await Promise.all(open.map(render));
    mark("drawn");
    state.ready = true;
  }

  main().catch((err) => {
    state.error = String(err);
    const box = document.getElementById("page-error");
    box.textContent = "The figures could not be drawn: " + err;
    box.hidden = false;
  });
})();
