<?xml version="1.0" encoding="UTF-8"?>
<!-- The shape of the CCSDS 505.0-B OEM/XML example (header, one segment with comments, state
     vectors, one covariance matrix); Moon-centred lnss numbers. -->
<oem  xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
      xsi:noNamespaceSchemaLocation="http://sanaregistry.org/r/ndmxml/ndmxml-1.0-master.xsd"
      id="CCSDS_OEM_VERS" version="2.0">

  <header>
    <COMMENT>OEM WITH OPTIONAL ACCELERATIONS</COMMENT>
    <CREATION_DATE>2025-11-04T17:22:31</CREATION_DATE>
    <ORIGINATOR>LNSS TEST</ORIGINATOR>
  </header>
  <body>
    <segment>
      <metadata>
        <OBJECT_NAME>ELFO</OBJECT_NAME>
        <OBJECT_ID>2025-001A</OBJECT_ID>
        <CENTER_NAME>MOON</CENTER_NAME>
        <REF_FRAME>ICRF</REF_FRAME>
        <TIME_SYSTEM>UTC</TIME_SYSTEM>
        <START_TIME>2025-11-09T00:00:00</START_TIME>
        <STOP_TIME>2025-11-09T00:03:00</STOP_TIME>
        <INTERPOLATION>HERMITE</INTERPOLATION>
        <INTERPOLATION_DEGREE>5</INTERPOLATION_DEGREE>
      </metadata>
      <data>
        <COMMENT>Produced by lnss &amp; hand-edited</COMMENT>
        <stateVector>
          <EPOCH>2025-11-09T00:00:00</EPOCH>
          <X units="km">1323.948737050397</X>
          <Y units="km">-992.0277619970721</Y>
          <Z units="km">2412.372936257937</Z>
          <X_DOT units="km/s">0.02223405030259873</X_DOT>
          <Y_DOT units="km/s">1.565275097927540</Y_DOT>
          <Z_DOT units="km/s">0.6314776569547297</Z_DOT>
          <X_DDOT units="km/s**2">-2.5927469013980237E-04</X_DDOT>
          <Y_DDOT units="km/s**2">1.9429625189465646E-04</Y_DDOT>
          <Z_DDOT units="km/s**2">-4.7250458900048004E-04</Z_DDOT>
        </stateVector>
        <stateVector>
          <EPOCH>2025-11-09T00:01:00</EPOCH>
          <X>1324.816013199333</X>
          <Y>-897.7726164995546</Y>
          <Z>2449.406790261649</Z>
          <X_DOT>0.006671434853283826</X_DOT>
          <Y_DOT>1.576183963453296</Y_DOT>
          <Z_DOT>0.6030221018669286</Z_DOT>
        </stateVector>
        <stateVector>
          <EPOCH>2025-11-09T00:03:00</EPOCH>
          <X units="km">1323.734040152611</X>
          <Y units="km">-707.5223219931596</Y>
          <Z units="km">2518.315011596541</Z>
          <X_DOT units="km/s">-0.02460858068016040</X_DOT>
          <Y_DOT units="km/s">1.593952154233498</Y_DOT>
          <Z_DOT units="km/s">0.5452891233549934</Z_DOT>
        </stateVector>
        <covarianceMatrix>
          <COMMENT>1 m, 1 mm/s</COMMENT>
          <EPOCH>2025-11-09T00:00:00</EPOCH>
          <COV_REF_FRAME>ICRF</COV_REF_FRAME>
          <CX_X units="km**2">1.0e-6</CX_X>
          <CY_X units="km**2">1.0e-8</CY_X>
          <CY_Y units="km**2">1.0e-6</CY_Y>
          <CZ_X units="km**2">1.0e-8</CZ_X>
          <CZ_Y units="km**2">1.0e-8</CZ_Y>
          <CZ_Z units="km**2">1.0e-6</CZ_Z>
          <CX_DOT_X units="km**2/s">1.0e-10</CX_DOT_X>
          <CX_DOT_Y units="km**2/s">1.0e-10</CX_DOT_Y>
          <CX_DOT_Z units="km**2/s">1.0e-10</CX_DOT_Z>
          <CX_DOT_X_DOT units="km**2/s**2">1.0e-12</CX_DOT_X_DOT>
          <CY_DOT_X units="km**2/s">1.0e-10</CY_DOT_X>
          <CY_DOT_Y units="km**2/s">1.0e-10</CY_DOT_Y>
          <CY_DOT_Z units="km**2/s">1.0e-10</CY_DOT_Z>
          <CY_DOT_X_DOT units="km**2/s**2">1.0e-14</CY_DOT_X_DOT>
          <CY_DOT_Y_DOT units="km**2/s**2">1.0e-12</CY_DOT_Y_DOT>
          <CZ_DOT_X units="km**2/s">1.0e-10</CZ_DOT_X>
          <CZ_DOT_Y units="km**2/s">1.0e-10</CZ_DOT_Y>
          <CZ_DOT_Z units="km**2/s">1.0e-10</CZ_DOT_Z>
          <CZ_DOT_X_DOT units="km**2/s**2">1.0e-14</CZ_DOT_X_DOT>
          <CZ_DOT_Y_DOT units="km**2/s**2">1.0e-14</CZ_DOT_Y_DOT>
          <CZ_DOT_Z_DOT units="km**2/s**2">1.0e-12</CZ_DOT_Z_DOT>
        </covarianceMatrix>
      </data>
    </segment>
  </body>
</oem>
