// The lnss offline 3D viewer (index.html): a Moon globe with the shipped lunar texture, the
// scene's CZML (lnss export: every position Moon-centred in MoonME, referenceFrame FIXED, which
// Cesium reads as the globe's own body-fixed frame), the Earth textured, a timeline and an
// animation widget. No Cesium ion: no token, no ion imagery or terrain, no geocoder.
(async function main() {
  "use strict";
  const status = document.getElementById("status");
  const report = (what) => { status.textContent += what + " "; document.title = "lnss viewer: error"; };
  window.addEventListener("error", (e) => report(e.message));
  window.addEventListener("unhandledrejection", (e) => report(String(e.reason && (e.reason.stack || e.reason))));
  const params = new URLSearchParams(window.location.search);
  if (params.get("legend") === "0") document.getElementById("legend").style.display = "none";
  Cesium.Ion.defaultAccessToken = "";
  // ?imagebitmap=0: decode images through <img> elements (Cesium's fallback). Headless Chromium
  // under --virtual-time-budget never resolves createImageBitmap(blob), Cesium's default path.
  if (params.get("imagebitmap") === "0") window.createImageBitmap = undefined;

  // A Moon-ellipsoid globe needs Cesium >= 1.116 (Ellipsoid.MOON, Ellipsoid.default); before
  // that the Moon is drawn as the CZML's "Moon" ellipsoid entity with the image material.
  const moonGlobe = Cesium.Ellipsoid.MOON !== undefined && "default" in Cesium.Ellipsoid;
  const common = {
    baseLayerPicker: false, geocoder: false, homeButton: false, sceneModePicker: false,
    navigationHelpButton: false, fullscreenButton: false, scene3DOnly: true,
    skyBox: false, skyAtmosphere: false, shadows: false,
    contextOptions: { webgl: { preserveDrawingBuffer: true } },
  };
  let viewer;
  if (moonGlobe) {
    Cesium.Ellipsoid.default = Cesium.Ellipsoid.MOON;
    const imagery = await Cesium.SingleTileImageryProvider.fromUrl("moon.jpg", {
      rectangle: Cesium.Rectangle.MAX_VALUE, ellipsoid: Cesium.Ellipsoid.MOON,
      credit: "Moon: openuniverse-common texture",
    });
    viewer = new Cesium.Viewer("cesiumContainer", Object.assign({
      globe: new Cesium.Globe(Cesium.Ellipsoid.MOON),
      baseLayer: new Cesium.ImageryLayer(imagery),
    }, common));
    viewer.scene.globe.enableLighting = false;
    viewer.scene.globe.showGroundAtmosphere = false;
    viewer.scene.globe.baseColor = Cesium.Color.GRAY;
  } else {
    viewer = new Cesium.Viewer("cesiumContainer", Object.assign({ globe: false, baseLayer: false }, common));
  }
  const scene = viewer.scene;
  scene.backgroundColor = Cesium.Color.BLACK;
  // Cesium's own Sun and Moon are placed from Earth-centred ephemerides: wrong in a Moon-fixed world.
  if (scene.sun) scene.sun.show = false;
  if (scene.moon) scene.moon.show = false;
  scene.camera.frustum.far = 2.0e9;  // [m] the Earth is 3.8e8 m away

  let source;
  try {
    source = await Cesium.CzmlDataSource.load(params.get("czml") || "scene.czml");
  } catch (e) {
    status.textContent = "could not load the CZML: " + e + " (open the page through a web server)";
    throw e;
  }
  await viewer.dataSources.add(source);
  viewer.clockTrackedDataSource = source;
  if (params.get("time")) viewer.clock.currentTime = Cesium.JulianDate.fromIso8601(params.get("time"));
  viewer.clock.shouldAnimate = params.get("animate") === "1";

  const earth = source.entities.getById("Earth");
  if (earth && earth.ellipsoid) earth.ellipsoid.material = new Cesium.ImageMaterialProperty({ image: "earth.jpg" });
  const moon = source.entities.getById("Moon");
  if (!moonGlobe && moon && moon.ellipsoid) {
    moon.ellipsoid.show = true;
    moon.ellipsoid.material = new Cesium.ImageMaterialProperty({ image: "moon.jpg" });
  }

  // Camera: at the Moon's centre's side, perpendicular to the Earth direction (the lines of
  // sight run across the picture), far enough to hold the LNSS orbits (or ?range_km=).
  const t0 = viewer.clock.currentTime;
  const start = viewer.clock.startTime, stop = viewer.clock.stopTime;
  const span_s = Cesium.JulianDate.secondsDifference(stop, start);
  let rmax_m = 0.0;
  for (const e of source.entities.values) {
    if (!e.path || !e.position) continue;
    for (let k = 0; k <= 200; ++k) {
      const p = e.position.getValue(Cesium.JulianDate.addSeconds(start, (span_s * k) / 200, new Cesium.JulianDate()));
      if (p) rmax_m = Math.max(rmax_m, Cesium.Cartesian3.magnitude(p));
    }
  }
  const moonRadius_m = 1737400.0;
  let range_m = Math.min(Math.max(3.2 * rmax_m, 6 * moonRadius_m), 60 * moonRadius_m);
  if (params.get("range_km")) range_m = 1000.0 * Number(params.get("range_km"));
  const toEarth = earth && earth.position.getValue(t0);
  let side = new Cesium.Cartesian3(1, 0, 0);
  if (toEarth) {
    Cesium.Cartesian3.cross(Cesium.Cartesian3.normalize(toEarth, new Cesium.Cartesian3()), Cesium.Cartesian3.UNIT_Z, side);
    if (Cesium.Cartesian3.magnitude(side) < 1e-6) side = new Cesium.Cartesian3(0, 1, 0);
    Cesium.Cartesian3.normalize(side, side);
  }
  scene.camera.lookAtTransform(Cesium.Matrix4.IDENTITY, Cesium.Cartesian3.multiplyByScalar(side, range_m, new Cesium.Cartesian3()));

  // Ready once the globe's tiles are in (headless screenshots wait for the title).
  const markReady = () => { document.title = "lnss viewer: ready"; window.lnssViewerReady = true; };
  if (!moonGlobe) markReady();
  else scene.globe.tileLoadProgressEvent.addEventListener((left) => { if (left === 0 && scene.globe.tilesLoaded) markReady(); });
  window.lnssViewer = viewer;
})();
