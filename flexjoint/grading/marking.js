// The marking page of python -m flexjoint manual: type points and comments, save a marks CSV.
// Runs from a local file with no server. It reads only the page's own JSON (the answers'
// keys), never puts text into the page as HTML, and keeps what is typed in this browser's
// local storage, so a reload does not lose it: by submission, question and the answer's
// digest, and only while the page shows the marks it showed when they were typed (a page
// written again after a merge shows the merged marks). "Save marks CSV" downloads the file
// that python -m flexjoint manual GRADES --merge FILE reads.
(function () {
  "use strict";
  var data = JSON.parse(document.getElementById("fj-marks-data").textContent);
  var cards = Array.prototype.slice.call(document.querySelectorAll("article.fj-answer"));
  var status = document.getElementById("fj-status");
  var count = document.getElementById("fj-count");
  var store = "flexjoint-marks:" + data.id;
  var saved = {};
  try {
    saved = JSON.parse(window.localStorage.getItem(store) || "{}") || {};
  } catch (e) {
    saved = {};
  }

  function fields(card) {
    return {points: card.querySelector("input.fj-points"),
            comment: card.querySelector("textarea.fj-comment")};
  }

  function valid(card) {
    var row = data.rows[Number(card.dataset.i)], f = fields(card), text = f.points.value.trim();
    var x = Number(text);
    var ok = text === "" || (/^[0-9]*\.?[0-9]*$/.test(text) && isFinite(x) && x >= 0 && x <= row.max);
    f.points.setCustomValidity(ok ? "" : "points from 0 to " + row.max);
    card.classList.toggle("fj-bad", !ok);
    card.classList.toggle("fj-done", ok && text !== "");
    return ok;
  }

  function tally() {
    var done = cards.filter(function (c) { return fields(c).points.value.trim() !== ""; });
    count.textContent = done.length + " of " + cards.length + " marked";
  }

  function key(row) {
    return [row.submission, row.question, row.digest].join("\u0000");
  }

  function remember() {
    var out = saved;
    cards.forEach(function (card) {
      var row = data.rows[Number(card.dataset.i)], f = fields(card);
      out[key(row)] = [f.points.value, f.comment.value, row.points, row.comment];
    });
    try {
      window.localStorage.setItem(store, JSON.stringify(out));
    } catch (e) { /* no storage (a private window): the page still saves its CSV */ }
  }

  // A CSV cell a spreadsheet never evaluates, as flexjoint.grading.escape.csv_cell makes it.
  function cell(value) {
    var v = String(value);
    if (/^'*[=+\-@\t\r\n\uff1d\uff0b\uff0d\uff20]/.test(v) &&
        !/^[+-]?([0-9]+(\.[0-9]*)?|\.[0-9]+)([eE][+-]?[0-9]+)?$/.test(v)) {
      v = "'" + v;
    }
    return /[",\r\n]/.test(v) ? '"' + v.replace(/"/g, '""') + '"' : v;
  }

  function csv() {
    var lines = [data.columns.map(cell).join(",")];
    cards.forEach(function (card) {
      var row = data.rows[Number(card.dataset.i)], f = fields(card);
      lines.push([row.submission, row.sheet, row.student, row.question, row.max,
                  f.points.value.trim(), f.comment.value, row.digest].map(cell).join(","));
    });
    return lines.join("\r\n") + "\r\n";
  }

  cards.forEach(function (card) {
    var row = data.rows[Number(card.dataset.i)], f = fields(card), kept = saved[key(row)];
    if (kept && kept.length === 4 && kept[2] === row.points && kept[3] === row.comment) {
      f.points.value = kept[0];
      f.comment.value = kept[1];
    }
    [f.points, f.comment].forEach(function (el) {
      el.addEventListener("input", function () {
        valid(card);
        tally();
        remember();
      });
    });
    valid(card);
  });
  tally();

  document.getElementById("fj-save").addEventListener("click", function () {
    var bad = cards.filter(function (c) { return !valid(c); });
    if (bad.length) {
      status.textContent = "Not saved: " + bad.length + " answer(s) have points outside their range " +
        "(marked in red).";
      bad[0].scrollIntoView({block: "center"});
      fields(bad[0]).points.focus();
      return;
    }
    var url = URL.createObjectURL(new Blob([csv()], {type: "text/csv;charset=utf-8"}));
    var a = document.createElement("a");
    a.href = url;
    a.download = data.filename;
    document.body.appendChild(a);
    a.click();
    a.remove();
    setTimeout(function () { URL.revokeObjectURL(url); }, 60000);
    status.textContent = "Saved " + data.filename + " (in your downloads). Merge it: " + data.merge;
  });
}());
