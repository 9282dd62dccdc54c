(function () {
  'use strict';
  var dataNode = document.getElementById('compare-data');
  if (!dataNode) return;
  var data = JSON.parse(dataNode.textContent);
  var $ = function (id) { return document.getElementById(id); };
  var selA = $('compare-a'), selB = $('compare-b'), imgA = $('compare-img-a'), imgB = $('compare-img-b');
  var wipe = $('wipe'), zoom = $('zoom'), zoomValue = $('zoom-value'), viewport = $('compare-viewport');
  var stage = $('compare-stage'), divider = $('compare-divider'), box = $('compare-selection');
  var status = $('compare-status');
  var W = data.width * data.scale, H = data.height * data.scale;
  var mode = 'wipe';
  var level = 1;

  data.images.forEach(function (im, i) {
    selA.appendChild(new Option(im.name, String(i)));
    selB.appendChild(new Option(im.name, String(i)));
  });
  selA.value = String(data.default_a);
  selB.value = String(data.default_b);

  function current(sel) { return data.images[Number(sel.value)] || data.images[0]; }

  function update() {
    var a = current(selA), b = current(selB);
    if (imgA.getAttribute('src') !== a.file) imgA.setAttribute('src', a.file);
    if (imgB.getAttribute('src') !== b.file) imgB.setAttribute('src', b.file);
    imgA.alt = a.name;
    imgB.alt = b.name;
    var p = mode === 'a' ? 100 : mode === 'b' ? 0 : Number(wipe.value);
    imgA.style.clipPath = 'inset(0 ' + (100 - p) + '% 0 0)';
    divider.style.left = p + '%';
    divider.style.display = mode === 'wipe' ? 'block' : 'none';
    var shown = mode === 'a' ? 'showing ' + a.name : mode === 'b' ? 'showing ' + b.name :
        a.name + ' left of the line, ' + b.name + ' right of it';
    status.textContent = shown + ' \u2014 zoom ' + level.toFixed(2).replace(/\.?0+$/, '') +
        '\u00d7. Click the image to toggle between the two, drag a rectangle to zoom on it.';
    document.querySelectorAll('figure[data-image]').forEach(function (f) {
      var i = f.getAttribute('data-image');
      f.classList.toggle('selected', i === selA.value || i === selB.value);
    });
  }

  function setZoom(z, cx, cy) {
    z = Math.max(1, Math.min(32, z));
    // Keep the image point under (cx, cy) of the viewport in place.
    if (cx === undefined) { cx = viewport.clientWidth / 2; cy = viewport.clientHeight / 2; }
    var ix = (viewport.scrollLeft + cx) / level, iy = (viewport.scrollTop + cy) / level;
    level = z;
    stage.style.width = (W * z) + 'px';
    stage.style.height = (H * z) + 'px';
    zoom.value = String(z);
    zoomValue.textContent = z.toFixed(2).replace(/\.?0+$/, '') + '\u00d7';
    viewport.scrollLeft = ix * z - cx;
    viewport.scrollTop = iy * z - cy;
    update();
  }

  viewport.style.width = W + 'px';
  viewport.style.height = H + 'px';
  setZoom(1);

  selA.addEventListener('change', update);
  selB.addEventListener('change', update);
  wipe.addEventListener('input', function () { mode = 'wipe'; update(); });
  zoom.addEventListener('input', function () { setZoom(Number(zoom.value)); });
  $('zoom-reset').addEventListener('click', function () { setZoom(1); viewport.scrollLeft = 0; viewport.scrollTop = 0; });
  $('swap').addEventListener('click', function () {
    var t = selA.value; selA.value = selB.value; selB.value = t; update();
  });

  var drag = null;
  function local(e) {
    var r = stage.getBoundingClientRect();
    return { x: Math.max(0, Math.min(r.width, e.clientX - r.left)), y: Math.max(0, Math.min(r.height, e.clientY - r.top)) };
  }
  stage.addEventListener('mousedown', function (e) {
    if (e.button !== 0) return;
    e.preventDefault();
    drag = local(e);
  });
  window.addEventListener('mousemove', function (e) {
    if (!drag) return;
    var p = local(e);
    box.style.display = 'block';
    box.style.left = Math.min(p.x, drag.x) + 'px';
    box.style.top = Math.min(p.y, drag.y) + 'px';
    box.style.width = Math.abs(p.x - drag.x) + 'px';
    box.style.height = Math.abs(p.y - drag.y) + 'px';
  });
  window.addEventListener('mouseup', function (e) {
    if (!drag) return;
    var p = local(e), start = drag;
    drag = null;
    box.style.display = 'none';
    var w = Math.abs(p.x - start.x), h = Math.abs(p.y - start.y);
    if (w < 5 && h < 5) {
      mode = mode === 'a' ? 'b' : 'a';
      update();
      return;
    }
    // Stage pixels at this zoom -> zoom 1 pixels, then fit the region in the viewport.
    var x = Math.min(p.x, start.x) / level, y = Math.min(p.y, start.y) / level;
    var z = Math.min(viewport.clientWidth / (w / level), viewport.clientHeight / (h / level));
    setZoom(z, 0, 0);
    viewport.scrollLeft = x * level;
    viewport.scrollTop = y * level;
  });

  document.querySelectorAll('figure[data-image]').forEach(function (f) {
    f.addEventListener('click', function () {
      selA.value = f.getAttribute('data-image');
      mode = 'wipe';
      update();
      var section = $('compare');
      if (section && section.scrollIntoView) section.scrollIntoView({ behavior: 'smooth', block: 'start' });
    });
  });

  var table = $('results');
  if (table && table.tHead) {
    Array.prototype.forEach.call(table.tHead.rows[0].cells, function (th, col) {
      th.addEventListener('click', function () {
        var body = table.tBodies[0], rows = Array.prototype.slice.call(body.rows);
        var dir = th.getAttribute('data-dir') === 'asc' ? -1 : 1;
        th.setAttribute('data-dir', dir > 0 ? 'asc' : 'desc');
        rows.sort(function (r1, r2) {
          var a = r1.cells[col].getAttribute('data-value'), b = r2.cells[col].getAttribute('data-value');
          var x = parseFloat(a), y = parseFloat(b);
          if (!isNaN(x) && !isNaN(y)) return (x - y) * dir;
          if (isNaN(x) !== isNaN(y)) return isNaN(x) ? 1 : -1;
          return String(a).localeCompare(String(b)) * dir;
        });
        rows.forEach(function (r) { body.appendChild(r); });
      });
    });
  }
})();
