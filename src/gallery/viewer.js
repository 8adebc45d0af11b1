// The 3D view of a model page: a binary glTF (GLB) drawn with WebGL, flat-shaded in its
// materials' colours; drag to rotate, wheel to zoom. Written for this project so the site needs no
// third-party script and no network. Usage: regmapView(canvas, base64Glb).
(function () {
  'use strict';

  var GLB_MAGIC = 0x46546c67, CHUNK_JSON = 0x4e4f534a, CHUNK_BIN = 0x004e4942;

  function decodeBase64(text) {
    var raw = atob(text);
    var bytes = new Uint8Array(raw.length);
    for (var i = 0; i < raw.length; i++) bytes[i] = raw.charCodeAt(i);
    return bytes.buffer;
  }

  // GLB: a 12-byte header, then chunks (length, type, data): the JSON chunk and the BIN chunk.
  function parseGlb(buffer) {
    var view = new DataView(buffer);
    if (buffer.byteLength < 12 || view.getUint32(0, true) !== GLB_MAGIC) {
      throw new Error('not a GLB file (no glTF magic)');
    }
    var json = null, bin = null, offset = 12;
    while (offset + 8 <= buffer.byteLength) {
      var length = view.getUint32(offset, true), type = view.getUint32(offset + 4, true);
      var data = buffer.slice(offset + 8, offset + 8 + length);
      if (type === CHUNK_JSON) json = JSON.parse(new TextDecoder().decode(data));
      else if (type === CHUNK_BIN) bin = data;
      offset += 8 + length;
    }
    if (!json) throw new Error('GLB without a JSON chunk');
    return { json: json, bin: bin };
  }

  var COMPONENTS = { SCALAR: 1, VEC2: 2, VEC3: 3, VEC4: 4 };
  var READERS = {
    5120: ['getInt8', 1], 5121: ['getUint8', 1], 5122: ['getInt16', 2],
    5123: ['getUint16', 2], 5125: ['getUint32', 4], 5126: ['getFloat32', 4]
  };

  // An accessor's values as a flat array, honouring byte offsets and strides.
  function readAccessor(gltf, bin, index) {
    var accessor = gltf.accessors[index];
    var bufferView = gltf.bufferViews[accessor.bufferView];
    var components = COMPONENTS[accessor.type];
    var reader = READERS[accessor.componentType];
    if (!components || !reader) throw new Error('unsupported accessor ' + index);
    var start = (bufferView.byteOffset || 0) + (accessor.byteOffset || 0);
    var stride = bufferView.byteStride || components * reader[1];
    var data = new DataView(bin);
    var out = new Float64Array(accessor.count * components);
    for (var i = 0; i < accessor.count; i++) {
      for (var c = 0; c < components; c++) {
        out[i * components + c] = data[reader[0]](start + i * stride + c * reader[1], true);
      }
    }
    return out;
  }

  // Every triangle of every primitive, unindexed, with its face normal and material colour.
  function triangles(glb) {
    var gltf = glb.json, positions = [], normals = [], colours = [];
    (gltf.meshes || []).forEach(function (mesh) {
      mesh.primitives.forEach(function (primitive) {
        if (primitive.mode !== undefined && primitive.mode !== 4) return;
        var p = readAccessor(gltf, glb.bin, primitive.attributes.POSITION);
        var index = primitive.indices !== undefined ? readAccessor(gltf, glb.bin, primitive.indices)
          : Array.from({ length: p.length / 3 }, function (_, i) { return i; });
        var colour = [0.7, 0.7, 0.7];
        var material = primitive.material !== undefined ? gltf.materials[primitive.material] : null;
        var factor = material && material.pbrMetallicRoughness &&
          material.pbrMetallicRoughness.baseColorFactor;
        // glTF colours are linear; the canvas shows sRGB.
        if (factor) colour = factor.slice(0, 3).map(function (c) { return Math.pow(c, 1 / 2.2); });
        for (var t = 0; t + 2 < index.length; t += 3) {
          var a = index[t] * 3, b = index[t + 1] * 3, c = index[t + 2] * 3;
          var u = [p[b] - p[a], p[b + 1] - p[a + 1], p[b + 2] - p[a + 2]];
          var v = [p[c] - p[a], p[c + 1] - p[a + 1], p[c + 2] - p[a + 2]];
          var n = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]];
          var len = Math.hypot(n[0], n[1], n[2]) || 1;
          [a, b, c].forEach(function (k) {
            positions.push(p[k], p[k + 1], p[k + 2]);
            normals.push(n[0] / len, n[1] / len, n[2] / len);
            colours.push(colour[0], colour[1], colour[2]);
          });
        }
      });
    });
    return {
      positions: new Float32Array(positions), normals: new Float32Array(normals),
      colours: new Float32Array(colours), count: positions.length / 3
    };
  }

  function bounds(positions) {
    var lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
    for (var i = 0; i < positions.length; i += 3) {
      for (var k = 0; k < 3; k++) {
        lo[k] = Math.min(lo[k], positions[i + k]);
        hi[k] = Math.max(hi[k], positions[i + k]);
      }
    }
    var centre = [0, 1, 2].map(function (k) { return (lo[k] + hi[k]) / 2; });
    var radius = Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]) / 2 || 1;
    return { centre: centre, radius: radius };
  }

  // Column-major 4×4 matrices, as WebGL takes them.
  function multiply(a, b) {
    var out = new Float32Array(16);
    for (var col = 0; col < 4; col++) {
      for (var row = 0; row < 4; row++) {
        var s = 0;
        for (var k = 0; k < 4; k++) s += a[k * 4 + row] * b[col * 4 + k];
        out[col * 4 + row] = s;
      }
    }
    return out;
  }
  function perspective(fovy, aspect, near, far) {
    var f = 1 / Math.tan(fovy / 2), d = near - far;
    return new Float32Array([f / aspect, 0, 0, 0, 0, f, 0, 0, 0, 0, (far + near) / d, -1,
      0, 0, 2 * far * near / d, 0]);
  }
  function translation(x, y, z) {
    return new Float32Array([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, x, y, z, 1]);
  }
  function rotationX(t) {
    var c = Math.cos(t), s = Math.sin(t);
    return new Float32Array([1, 0, 0, 0, 0, c, s, 0, 0, -s, c, 0, 0, 0, 0, 1]);
  }
  function rotationY(t) {
    var c = Math.cos(t), s = Math.sin(t);
    return new Float32Array([c, 0, -s, 0, 0, 1, 0, 0, s, 0, c, 0, 0, 0, 0, 1]);
  }

  var VERTEX = 'attribute vec3 position; attribute vec3 normal; attribute vec3 colour;' +
    'uniform mat4 modelView; uniform mat4 projection; uniform mat3 normalMatrix;' +
    'varying vec3 vNormal; varying vec3 vColour;' +
    'void main() { vNormal = normalMatrix * normal; vColour = colour;' +
    '  gl_Position = projection * modelView * vec4(position, 1.0); }';
  // Two-sided light from the viewer's upper left, so inner walls of open shells show too.
  var FRAGMENT = 'precision mediump float; varying vec3 vNormal; varying vec3 vColour;' +
    'void main() { float d = abs(dot(normalize(vNormal), normalize(vec3(-0.3, 0.5, 1.0))));' +
    '  gl_FragColor = vec4(vColour * (0.35 + 0.65 * d), 1.0); }';

  function compile(gl, type, source) {
    var shader = gl.createShader(type);
    gl.shaderSource(shader, source);
    gl.compileShader(shader);
    if (!gl.getShaderParameter(shader, gl.COMPILE_STATUS)) {
      throw new Error('shader: ' + gl.getShaderInfoLog(shader));
    }
    return shader;
  }

  function buffer(gl, program, name, data) {
    var location = gl.getAttribLocation(program, name);
    gl.bindBuffer(gl.ARRAY_BUFFER, gl.createBuffer());
    gl.bufferData(gl.ARRAY_BUFFER, data, gl.STATIC_DRAW);
    gl.enableVertexAttribArray(location);
    gl.vertexAttribPointer(location, 3, gl.FLOAT, false, 0, 0);
  }

  window.regmapView = function (canvas, base64Glb) {
    try {
      // preserveDrawingBuffer: the drawn frame stays readable (screenshots, tests).
      var gl = canvas.getContext('webgl', { preserveDrawingBuffer: true, antialias: true });
      if (!gl) throw new Error('this browser offers no WebGL');
      var mesh = triangles(parseGlb(decodeBase64(base64Glb)));
      var program = gl.createProgram();
      gl.attachShader(program, compile(gl, gl.VERTEX_SHADER, VERTEX));
      gl.attachShader(program, compile(gl, gl.FRAGMENT_SHADER, FRAGMENT));
      gl.linkProgram(program);
      if (!gl.getProgramParameter(program, gl.LINK_STATUS)) {
        throw new Error('program: ' + gl.getProgramInfoLog(program));
      }
      gl.useProgram(program);
      buffer(gl, program, 'position', mesh.positions);
      buffer(gl, program, 'normal', mesh.normals);
      buffer(gl, program, 'colour', mesh.colours);
      var box = bounds(mesh.positions);
      var state = { yaw: 0.6, pitch: 0.45, distance: 2.2 * box.radius };
      var uniforms = {
        modelView: gl.getUniformLocation(program, 'modelView'),
        projection: gl.getUniformLocation(program, 'projection'),
        normalMatrix: gl.getUniformLocation(program, 'normalMatrix')
      };
      gl.enable(gl.DEPTH_TEST);
      var draw = function () {
        gl.viewport(0, 0, canvas.width, canvas.height);
        gl.clearColor(1, 1, 1, 1);
        gl.clear(gl.COLOR_BUFFER_BIT | gl.DEPTH_BUFFER_BIT);
        var rotation = multiply(rotationX(state.pitch), rotationY(state.yaw));
        var modelView = multiply(translation(0, 0, -state.distance),
          multiply(rotation, translation(-box.centre[0], -box.centre[1], -box.centre[2])));
        var normalMatrix = new Float32Array([rotation[0], rotation[1], rotation[2], rotation[4],
          rotation[5], rotation[6], rotation[8], rotation[9], rotation[10]]);
        gl.uniformMatrix4fv(uniforms.modelView, false, modelView);
        gl.uniformMatrix4fv(uniforms.projection, false, perspective(0.8,
          canvas.width / canvas.height, box.radius * 0.05, state.distance + 4 * box.radius));
        gl.uniformMatrix3fv(uniforms.normalMatrix, false, normalMatrix);
        gl.drawArrays(gl.TRIANGLES, 0, mesh.count);
      };
      var pending = false;
      var redraw = function () {
        if (pending) return;
        pending = true;
        requestAnimationFrame(function () { pending = false; draw(); });
      };
      var last = null;
      canvas.addEventListener('pointerdown', function (e) {
        last = [e.clientX, e.clientY];
        canvas.setPointerCapture(e.pointerId);
      });
      canvas.addEventListener('pointermove', function (e) {
        if (!last) return;
        state.yaw += (e.clientX - last[0]) * 0.01;
        state.pitch = Math.max(-1.55, Math.min(1.55, state.pitch + (e.clientY - last[1]) * 0.01));
        last = [e.clientX, e.clientY];
        redraw();
      });
      canvas.addEventListener('pointerup', function () { last = null; });
      canvas.addEventListener('wheel', function (e) {
        e.preventDefault();
        state.distance = Math.max(box.radius * 1.05,
          Math.min(box.radius * 20, state.distance * Math.exp(e.deltaY * 0.001)));
        redraw();
      }, { passive: false });
      draw();
      canvas.dataset.triangles = String(mesh.count / 3);
    } catch (e) {
      console.error('3D view: ' + e.message);
      var message = document.createElement('p');
      message.className = 'fail';
      message.textContent = '3D view unavailable: ' + e.message;
      canvas.replaceWith(message);
    }
  };
})();
