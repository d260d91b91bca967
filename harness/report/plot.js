// Draws each figure of a harness report (harness/report/plot.hpp: a <div class="figure"> holding its JSON) with uPlot: drag
// to zoom the x axis, double-click to reset, the legend reads the values under the cursor; the panels of a figure
// that share their x axis zoom and move their cursor together. Shaded spans, limit lines and markers are drawn by
// hooks in data coordinates, so they follow a zoom. The charts of a figure are its element's `plots`.
"use strict";
(() => {
  const palette = ["#1f5fbf", "#d9534f", "#2e8b3e", "#8a5bbf", "#e08a1e", "#3aa6b9"];
  const dashes = { solid: [], dashed: [6, 4], dotted: [1.5, 3] };
  const limitColor = "#c00";
  let figures = 0;

  /// Each span as a band over the plot's height, its label at its lower left.
  function shade(u, spans, color) {
    const { ctx, bbox } = u;
    const ratio = uPlot.pxRatio;
    ctx.save();
    ctx.font = `${9 * ratio}px sans-serif`;
    ctx.textAlign = "left"; // uPlot leaves the axes' alignment in the context
    ctx.textBaseline = "alphabetic";
    for (const [from, to, label] of spans) {
      const left = u.valToPos(from, "x", true), right = u.valToPos(to, "x", true);
      const x = Math.max(left, bbox.left), width = Math.min(right, bbox.left + bbox.width) - x;
      if (width < -0.5 * ratio) continue;
      ctx.fillStyle = color;
      ctx.fillRect(x, bbox.top, Math.max(width, 0.5 * ratio), bbox.height);
      if (label && left >= bbox.left) {
        ctx.fillStyle = "#556";
        ctx.fillText(label, left + 2 * ratio, bbox.top + bbox.height - 4 * ratio);
      }
    }
    ctx.restore();
  }

  function drawLimitsAndMarkers(u, panel) {
    const { ctx, bbox } = u;
    const ratio = uPlot.pxRatio;
    ctx.save();
    ctx.beginPath();
    ctx.rect(bbox.left, bbox.top, bbox.width, bbox.height);
    ctx.clip();
    ctx.font = `${10 * ratio}px sans-serif`;
    ctx.textAlign = "left";
    ctx.textBaseline = "alphabetic";
    ctx.strokeStyle = ctx.fillStyle = limitColor;
    ctx.lineWidth = 1.5 * ratio;
    for (const [from, to, value, label] of panel.limits) {
      const y = u.valToPos(value, "y", true);
      const left = u.valToPos(from ?? u.scales.x.min, "x", true), right = u.valToPos(to ?? u.scales.x.max, "x", true);
      ctx.setLineDash([5 * ratio, 3 * ratio]);
      ctx.beginPath();
      ctx.moveTo(left, y);
      ctx.lineTo(right, y);
      ctx.stroke();
      if (label) ctx.fillText(label, Math.max(left, bbox.left) + 3 * ratio, y - 3 * ratio);
    }
    ctx.setLineDash([]);
    ctx.lineWidth = 2 * ratio;
    for (const [x, y, label] of panel.markers) {
      const px = u.valToPos(x, "x", true), py = u.valToPos(y, "y", true), r = 5 * ratio;
      ctx.beginPath();
      ctx.moveTo(px - r, py - r);
      ctx.lineTo(px + r, py + r);
      ctx.moveTo(px - r, py + r);
      ctx.lineTo(px + r, py - r);
      ctx.stroke();
      if (label) ctx.fillText(label, px + r + 2 * ratio, py + 3 * ratio);
    }
    ctx.restore();
  }

  function seriesOptions(s, color) {
    const options = { label: s.title, stroke: color, width: s.width, dash: dashes[s.stroke], spanGaps: false };
    if (s.mark === "dots") {
      options.paths = () => null;
      options.points = { show: true, size: 3, stroke: color, fill: color };
    } else {
      options.points = { show: s.mark === "line_and_points", size: 6, fill: color };
    }
    return options;
  }

  const day = 86400; // s

  /// Dates spread over a day at least: the nights of one day, or a first night alone, are not drawn over years.
  function xScale(panel) {
    if (!panel.x_is_date) return { time: false };
    const xs = panel.series.flatMap((s) => s.x).filter((x) => x !== null);
    const first = Math.min(...xs), last = Math.max(...xs);
    // Only the automatic range, which starts at the first date (and for one date ends 1000 days later: uPlot's), is
    // widened: a zoom keeps what was selected.
    const widened = (u, min, max) => (min === first && max >= last && last - first < day
      ? [first - day / 2, last + day / 2] : [min, max]);
    return { time: true, range: widened };
  }

  /// A fixed range, or the data's widened to every limit drawn, so that a value is seen against its limit.
  function yScale(panel) {
    if (panel.y_range) return { range: panel.y_range };
    if (!panel.limits.length) return {};
    const levels = panel.limits.map((limit) => limit[2]);
    return {
      range: (u, min, max) => uPlot.rangeNum(Math.min(min ?? Infinity, ...levels), Math.max(max ?? -Infinity, ...levels),
        0.1, true),
    };
  }

  function chartOptions(figure, panel, key, width) {
    let next = 0;
    // The x of a panel without a label of its own is the one the figure's last panel names (a shared time axis).
    const series = [{ label: panel.x_label || figure.panels[figure.panels.length - 1].x_label || "x" }];
    for (const s of panel.series) series.push(seriesOptions(s, s.color || palette[next++ % palette.length]));
    const options = {
      width,
      height: figure.panel_height,
      series,
      scales: { x: xScale(panel), y: yScale(panel) },
      axes: [{ label: panel.x_label }, { label: panel.y_label, size: 60 }],
      legend: { live: true },
      hooks: {
        drawClear: [(u) => { shade(u, panel.moves, "#e6ecfa"); shade(u, panel.alerts, "#ffd0d0"); }],
        draw: [(u) => drawLimitsAndMarkers(u, panel)],
      },
    };
    if (figure.shared_x) options.cursor = { sync: { key, scales: ["x", null] } };
    return options;
  }

  function drawFigure(element) {
    const figure = JSON.parse(element.querySelector("script").textContent);
    const key = `figure-${figures++}`;
    const columns = Math.max(figure.columns, 1);
    const width = Math.floor(figure.width / columns);
    element.style.display = "grid";
    element.style.gridTemplateColumns = `repeat(${columns}, ${width}px)`;
    element.plots = figure.panels.map((panel) => {
      const box = document.createElement("div");
      box.className = "panel";
      box.dataset.yLabel = panel.y_label;
      element.appendChild(box);
      const data = panel.series.length ? uPlot.join(panel.series.map((s) => [s.x, s.y])) : [[]];
      return new uPlot(chartOptions(figure, panel, key, width), data, box);
    });
  }

  document.addEventListener("DOMContentLoaded", () => document.querySelectorAll("div.figure").forEach(drawFigure));
})();
