// The index: filter rows by free text and by genus, type, colours and target; sort by a column
// heading. Plain DOM, no library: the page opens from file:// with no network.
(function () {
  'use strict';
  var table = document.getElementById('models');
  var rows = Array.prototype.slice.call(table.tBodies[0].rows);
  var selects = {
    genus: document.getElementById('filter-genus'),
    type: document.getElementById('filter-type'),
    colours: document.getElementById('filter-colours'),
    target: document.getElementById('filter-target')
  };
  var text = document.getElementById('filter');
  var shown = document.getElementById('shown');

  function numericOrText(a, b) {
    var x = parseFloat(a), y = parseFloat(b);
    if (!isNaN(x) && !isNaN(y)) return x - y;
    if (!isNaN(x)) return -1;
    if (!isNaN(y)) return 1;
    return String(a).localeCompare(String(b));
  }

  // Each select offers the values present, in natural order.
  Object.keys(selects).forEach(function (key) {
    var values = [];
    rows.forEach(function (r) {
      var v = r.dataset[key];
      if (v !== '' && values.indexOf(v) < 0) values.push(v);
    });
    values.sort(numericOrText);
    values.forEach(function (v) {
      var o = document.createElement('option');
      o.value = v;
      o.textContent = v;
      selects[key].appendChild(o);
    });
    selects[key].addEventListener('change', apply);
  });

  function apply() {
    var needle = text.value.trim().toLowerCase();
    var count = 0;
    rows.forEach(function (r) {
      var d = r.dataset;
      var ok = Object.keys(selects).every(function (key) {
        return selects[key].value === '' || d[key] === selects[key].value;
      });
      if (ok && needle) {
        ok = [d.name, d.type, d.target, 'genus ' + d.genus].join(' ').toLowerCase().indexOf(needle) >= 0;
      }
      r.hidden = !ok;
      if (ok) count += 1;
    });
    shown.textContent = count + ' of ' + rows.length + ' shown';
  }
  text.addEventListener('input', apply);

  // Sorting: a click on a heading with data-key sorts by it; a second click reverses.
  Array.prototype.forEach.call(document.querySelectorAll('table.sortable'), function (t) {
    var body = t.tBodies[0];
    Array.prototype.forEach.call(t.tHead.rows[0].cells, function (th) {
      var key = th.dataset.key;
      if (!key) return;
      th.classList.add('sort');
      th.addEventListener('click', function () {
        var descending = th.dataset.order === 'asc';
        Array.prototype.forEach.call(t.tHead.rows[0].cells, function (c) { delete c.dataset.order; });
        th.dataset.order = descending ? 'desc' : 'asc';
        var sorted = Array.prototype.slice.call(body.rows).sort(function (a, b) {
          var c = numericOrText(a.dataset[key], b.dataset[key]);
          return descending ? -c : c;
        });
        sorted.forEach(function (r) { body.appendChild(r); });
      });
    });
  });
  apply();
})();
