// objscan's mesh viewer (dataset site): three.js's PLYLoader and
// OrbitControls on a scan page's <div class="viewer" data-model="...">.
// The model is a script (models/<id>.js) calling objscanMesh(id, base64 of
// a binary PLY), so that pages work from a file:// URL, where browsers
// refuse to fetch files. The viewer starts where the thumbnail was taken
// (data-eye, data-target, data-down) and says how it went in data-viewer
// ("loading", "ready", "error: ...") with data-vertices and data-triangles;
// script errors are listed in <body data-errors>, for tests and for people.
(function () {
  'use strict';
  var errors = [];
  function noteError(message) {
    errors.push(String(message));
    if (document.body) document.body.setAttribute('data-errors', errors.join(' | '));
  }
  window.addEventListener('error', function (e) { noteError(e.message || e); });
  var consoleError = console.error;
  console.error = function () {
    noteError(Array.prototype.join.call(arguments, ' '));
    consoleError.apply(console, arguments);
  };

  var waiting = {};  // id -> function(ArrayBuffer)
  window.objscanMesh = function (id, base64) {
    var done = waiting[id];
    if (!done) return;
    delete waiting[id];
    var text = atob(base64);
    var bytes = new Uint8Array(text.length);
    for (var i = 0; i < text.length; ++i) bytes[i] = text.charCodeAt(i);
    done(bytes.buffer);
  };

  function fail(el, message) {
    el.setAttribute('data-viewer', 'error: ' + message);
    el.innerHTML = '<p class="viewer-status">' + message + '</p>';
  }

  function vector(el, name) {
    var v = el.getAttribute(name);
    if (!v) return null;
    try {
      var a = JSON.parse(v);
      return a.length === 3 ? new THREE.Vector3(a[0], a[1], a[2]) : null;
    } catch (e) { return null; }
  }

  function show(el, buffer) {
    var geometry = new THREE.PLYLoader().parse(buffer);
    geometry.computeVertexNormals();
    geometry.computeBoundingSphere();
    var colors = !!geometry.getAttribute('color');
    var material = new THREE.MeshLambertMaterial({
      vertexColors: colors ? THREE.VertexColors : THREE.NoColors,
      color: colors ? 0xffffff : 0xc8c8c8,
      side: THREE.DoubleSide
    });
    var renderer;
    try {
      renderer = new THREE.WebGLRenderer({ antialias: true, preserveDrawingBuffer: true });
    } catch (e) {
      fail(el, 'WebGL is not available in this browser');
      return;
    }
    var width = el.clientWidth || 640, height = el.clientHeight || 480;
    renderer.setPixelRatio(window.devicePixelRatio || 1);
    renderer.setSize(width, height);
    renderer.setClearColor(0xeef0f4);
    el.innerHTML = '';
    el.appendChild(renderer.domElement);

    var scene = new THREE.Scene();
    scene.add(new THREE.Mesh(geometry, material));
    scene.add(new THREE.AmbientLight(0xffffff, 0.45));
    var sphere = geometry.boundingSphere;
    var camera = new THREE.PerspectiveCamera(40, width / height, sphere.radius / 100, sphere.radius * 20);
    var headlight = new THREE.DirectionalLight(0xffffff, 0.65);
    camera.add(headlight);
    scene.add(camera);

    // The thumbnail's view if the page has it, else from the first camera's side (its frame: y down, z ahead).
    var eye = vector(el, 'data-eye'), target = vector(el, 'data-target'), down = vector(el, 'data-down');
    if (!eye || !target) {
      target = sphere.center.clone();
      eye = target.clone().add(new THREE.Vector3(0, 0, -2.5 * sphere.radius));
      down = new THREE.Vector3(0, 1, 0);
    }
    camera.up.copy(down ? down.clone().negate() : new THREE.Vector3(0, -1, 0));
    camera.position.copy(eye);
    camera.lookAt(target);

    var controls = new THREE.OrbitControls(camera, renderer.domElement);
    controls.target.copy(target);
    controls.update();
    function render() { renderer.render(scene, camera); }
    controls.addEventListener('change', render);
    window.addEventListener('resize', function () {
      var w = el.clientWidth || width, h = el.clientHeight || height;
      camera.aspect = w / h;
      camera.updateProjectionMatrix();
      renderer.setSize(w, h);
      render();
    });
    render();
    el.setAttribute('data-vertices', geometry.getAttribute('position').count);
    el.setAttribute('data-triangles', geometry.index ? geometry.index.count / 3 : 0);
    el.setAttribute('data-viewer', 'ready');
  }

  function start(el) {
    if (typeof THREE === 'undefined' || !THREE.PLYLoader || !THREE.OrbitControls) {
      fail(el, 'three.js did not load');
      return;
    }
    var id = el.getAttribute('data-id'), src = el.getAttribute('data-model');
    el.setAttribute('data-viewer', 'loading');
    waiting[id] = function (buffer) {
      try {
        show(el, buffer);
      } catch (e) {
        noteError(e.message);
        fail(el, 'cannot show the mesh: ' + e.message);
      }
    };
    var script = document.createElement('script');
    script.src = src;
    script.onerror = function () { fail(el, 'cannot load ' + src); };
    document.head.appendChild(script);
  }

  document.addEventListener('DOMContentLoaded', function () {
    if (errors.length) document.body.setAttribute('data-errors', errors.join(' | '));
    var viewers = document.querySelectorAll('.viewer');
    for (var i = 0; i < viewers.length; ++i) start(viewers[i]);
  });
})();
