<?xml version="1.0" encoding="UTF-8"?>
<oem xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" id="CCSDS_OEM_VERS" version="3.0">
  <header>
    <COMMENT>Scene: scenes/elfo.toml</COMMENT>
    <COMMENT>Ephemeris: Swiss Ephemeris 2.10.03-deb1 (JPL DE431 files in /usr/share/libswe/ephe)</COMMENT>
    <CREATION_DATE>2026-12-22T05:52:37.000000000</CREATION_DATE>
    <ORIGINATOR>lnss 0.1.0</ORIGINATOR>
  </header>
  <body>
    <segment>
      <metadata>
        <COMMENT>Propagated by lnss: RKF7(8) (Boost.Odeint) with lunar gravity GL0660B (built-in) 50x50 + Earth + Sun</COMMENT>
        <OBJECT_NAME>ELFO</OBJECT_NAME>
        <OBJECT_ID>LNSS-ELFO</OBJECT_ID>
        <CENTER_NAME>MOON</CENTER_NAME>
        <REF_FRAME>ICRF</REF_FRAME>
        <TIME_SYSTEM>UTC</TIME_SYSTEM>
        <START_TIME>2025-11-09T00:00:00.000000000</START_TIME>
        <STOP_TIME>2025-11-09T00:28:48.000000000</STOP_TIME>
        <INTERPOLATION>HERMITE</INTERPOLATION>
        <INTERPOLATION_DEGREE>5</INTERPOLATION_DEGREE>
      </metadata>
      <data>
        <stateVector>
          <EPOCH>2025-11-09T00:00:00.000000000</EPOCH>
          <X units="km">1.323948737050397E+03</X>
          <Y units="km">-9.920277619970721E+02</Y>
          <Z units="km">2.412372936257937E+03</Z>
          <X_DOT units="km/s">2.2234050302598728E-02</X_DOT>
          <Y_DOT units="km/s">1.5652750979275395E+00</Y_DOT>
          <Z_DOT units="km/s">6.314776569547297E-01</Z_DOT>
          <X_DDOT units="km/s**2">-2.5927469013980237E-04</X_DDOT>
          <Y_DDOT units="km/s**2">1.9429625189465646E-04</Y_DDOT>
          <Z_DDOT units="km/s**2">-4.7250458900048004E-04</Z_DDOT>
        </stateVector>
        <stateVector>
          <EPOCH>2025-11-09T00:01:00.000000000</EPOCH>
          <X units="km">1.3248160131993326E+03</X>
          <Y units="km">-8.977726164995546E+02</Y>
          <Z units="km">2.449406790261649E+03</Z>
          <X_DOT units="km/s">6.675383004764593E-03</X_DOT>
          <Y_DOT units="km/s">1.5763772230426905E+00</Y_DOT>
          <Z_DOT units="km/s">6.029151803828335E-01</Z_DOT>
          <X_DDOT units="km/s**2">-2.5925204239243316E-04</X_DDOT>
          <Y_DDOT units="km/s**2">1.7571167588608094E-04</Y_DDOT>
          <Z_DDOT units="km/s**2">-4.794006420503104E-04</Z_DDOT>
        </stateVector>
        <stateVector>
          <EPOCH>2025-11-09T00:02:00.000000000</EPOCH>
          <X units="km">1.3247501522361282E+03</X>
          <Y units="km">-8.028850073375152E+02</Y>
          <Z units="km">2.484715123162515E+03</Z>
          <X_DOT units="km/s">-8.86484541962151E-03</X_DOT>
          <Y_DOT units="km/s">1.586353941122693E+00</Y_DOT>
          <Z_DOT units="km/s">5.739709938109743E-01</Z_DOT>
          <X_DDOT units="km/s**2">-2.586619264014277E-04</X_DDOT>
          <Y_DDOT units="km/s**2">1.5679920431870953E-04</Y_DDOT>
          <Z_DDOT units="km/s**2">-4.85225999986056E-04</Z_DDOT>
        </stateVector>
        <stateVector>
          <EPOCH>2025-11-09T00:03:00.000000000</EPOCH>
          <X units="km">1.323753275220674E+03</X>
          <Y units="km">-7.074329896721236E+02</Y>
          <Z units="km">2.518276967732188E+03</Z>
          <X_DOT units="km/s">-2.435292264371862E-02</X_DOT>
          <Y_DOT units="km/s">1.595188552081243E+00</Y_DOT>
          <Z_DOT units="km/s">5.447097449683768E-01</Z_DOT>
          <X_DDOT units="km/s**2">-2.5751553442602065E-04</X_DDOT>
          <Y_DDOT units="km/s**2">1.376579587666834E-04</Y_DDOT>
          <Z_DDOT units="km/s**2">-4.899671287283054E-04</Z_DDOT>
        </stateVector>
        <stateVector>
          <EPOCH>2025-11-09T00:04:00.000000000</EPOCH>
          <X units="km">1.321829505806404E+03</X>
          <Y units="km">-6.114854422508955E+02</Y>
          <Z units="km">2.5500752599674216E+03</Z>
          <X_DOT units="km/s">-3.975580787624198E-02</X_DOT>
          <Y_DOT units="km/s">1.6028703031264795E+00</Y_DOT>
          <Z_DOT units="km/s">5.151968936290299E-01</Z_DOT>
          <X_DDOT units="km/s**2">-2.558240587255021E-04</X_DDOT>
          <Y_DDOT units="km/s**2">1.1838706080401673E-04</Y_DDOT>
          <Z_DDOT units="km/s**2">-4.936104941977686E-04</Z_DDOT>
        </stateVector>
        <stateVector>
          <EPOCH>2025-11-09T00:05:00.000000000</EPOCH>
          <X units="km">1.3189849299481616E+03</X>
          <Y units="km">-5.151117105700236E+02</Y>
          <Z units="km">2.5800968878127486E+03</Z>
          <X_DOT units="km/s">-5.504113186146174E-02</X_DOT>
          <Y_DOT units="km/s">1.6093943887609898E+00</Y_DOT>
          <Z_DOT units="km/s">4.854987116116857E-01</Z_DOT>
          <X_DDOT units="km/s**2">-2.5359869155913173E-04</X_DDOT>
          <Y_DDOT units="km/s**2">9.908563200481109E-05</Y_DDOT>
          <Z_DDOT units="km/s**2">-4.961425623150588E-04</Z_DDOT>
        </stateVector>
        <stateVector>
          <EPOCH>2025-11-09T00:06:00.000000000</EPOCH>
          <X units="km">1.315227549657861E+03</X>
          <Y units="km">-4.1838125226798654E+02</Y>
          <Z units="km">2.608332726524741E+03</Z>
          <X_DOT units="km/s">-7.017752400036147E-02</X_DOT>
          <Y_DOT units="km/s">1.6147618536514062E+00</Y_DOT>
          <Z_DOT units="km/s">4.5568155816208986E-01</Z_DOT>
          <X_DDOT units="km/s**2">-2.508638204288624E-04</X_DDOT>
          <Y_DDOT units="km/s**2">7.985027190841545E-05</Y_DDOT>
          <Z_DDOT units="km/s**2">-4.975785063189522E-04</Z_DDOT>
        </stateVector>
        <stateVector>
          <EPOCH>2025-11-09T00:07:00.000000000</EPOCH>
          <X units="km">1.3105672060275679E+03</X>
          <Y units="km">-3.213632836043708E+02</Y>
          <Z units="km">2.634777608964768E+03</Z>
          <X_DOT units="km/s">-8.513502940951332E-02</X_DOT>
          <Y_DOT units="km/s">1.6189797135705544E+00</Y_DOT>
          <Z_DOT units="km/s">4.2581104757220305E-01</Z_DOT>
          <X_DDOT units="km/s**2">-2.47640904128052E-04</X_DDOT>
          <Y_DDOT units="km/s**2">6.077952083975011E-05</Y_DDOT>
          <Z_DDOT units="km/s**2">-4.97926614383172E-04</Z_DDOT>
        </stateVector>
        <stateVector>
          <EPOCH>2025-11-09T00:08:00.000000000</EPOCH>
          <X units="km">1.3050154923695559E+03</X>
          <Y units="km">-2.2412643398484448E+02</Y>
          <Z units="km">2.659430272078491E+03</Z>
          <X_DOT units="km/s">-9.988528401957576E-02</X_DOT>
          <Y_DOT units="km/s">1.6220603748780004E+00</Y_DOT>
          <Z_DOT units="km/s">3.9595146346789227E-01</Z_DOT>
          <X_DDOT units="km/s**2">-2.439605640196772E-04</X_DDOT>
          <Y_DDOT units="km/s**2">4.195770606229019E-05</Y_DDOT>
          <Z_DDOT units="km/s**2">-4.972197708582193E-04</Z_DDOT>
        </stateVector>
        <stateVector>
          <EPOCH>2025-11-09T00:09:00.000000000</EPOCH>
          <X units="km">1.2985856487218062E+03</X>
          <Y units="km">-1.2673843664442809E+02</Y>
          <Z units="km">2.682293250637296E+03</Z>
          <X_DOT units="km/s">-1.1440176104298222E-01</X_DOT>
          <Y_DOT units="km/s">1.6240213035691177E+00</Y_DOT>
          <Z_DOT units="km/s">3.661651164139883E-01</Z_DOT>
          <X_DDOT units="km/s**2">-2.3985342146667168E-04</X_DDOT>
          <Y_DDOT units="km/s**2">2.3469154839425136E-05</Y_DDOT>
          <Z_DDOT units="km/s**2">-4.954908600946067E-04</Z_DDOT>
        </stateVector>
        <stateVector>
          <EPOCH>2025-11-09T00:10:00.000000000</EPOCH>
          <X units="km">1.2912924516111012E+03</X>
          <Y units="km">-2.926582506934386E+01</Y>
          <Z units="km">2.703372758854628E+03</Z>
          <X_DOT units="km/s">-1.286597709739434E-01</X_DOT>
          <Y_DOT units="km/s">1.6248850252750879E+00</Y_DOT>
          <Z_DOT units="km/s">3.3651234391429847E-01</Z_DOT>
          <X_DDOT units="km/s**2">-2.3535009783199295E-04</X_DDOT>
          <Y_DDOT units="km/s**2">5.398194434592223E-06</Y_DDOT>
          <Z_DDOT units="km/s**2">-4.9277276644288726E-04</Z_DDOT>
        </stateVector>
        <stateVector>
          <EPOCH>2025-11-09T00:11:00.000000000</EPOCH>
          <X units="km">1.2831521011465015E+03</X>
          <Y units="km">6.822636127847746E+01</Y>
          <Z units="km">2.722678562907535E+03</Z>
          <X_DOT units="km/s">-1.4263661477700862E-01</X_DOT>
          <Y_DOT units="km/s">1.6246786346808008E+00</Y_DOT>
          <Z_DOT units="km/s">3.0705100468485574E-01</Z_DOT>
          <X_DDOT units="km/s**2">-2.3048774589034307E-04</X_DDOT>
          <Y_DDOT units="km/s**2">-1.2189506136618703E-05</Y_DDOT>
          <Z_DDOT units="km/s**2">-4.891190926362093E-04</Z_DDOT>
        </stateVector>
        <stateVector>
          <EPOCH>2025-11-09T00:12:00.000000000</EPOCH>
          <X units="km">1.2741820917115184E+03</X>
          <Y units="km">1.6567483164799956E+02</Y>
          <Z units="km">2.7402238041466167E+03</Z>
          <X_DOT units="km/s">-1.5631183949263485E-01</X_DOT>
          <Y_DOT units="km/s">1.623433367458198E+00</Y_DOT>
          <Z_DOT units="km/s">2.778357807755468E-01</Z_DOT>
          <X_DDOT units="km/s**2">-2.253023445412018E-04</X_DDOT>
          <Y_DDOT units="km/s**2">-2.9223060732600437E-05</Y_DDOT>
          <Z_DDOT units="km/s**2">-4.8457901994993446E-04</Z_DDOT>
        </stateVector>
        <stateVector>
          <EPOCH>2025-11-09T00:13:00.000000000</EPOCH>
          <X units="km">1.2644010795616866E+03</X>
          <Y units="km">2.6301827958107484E+02</Y>
          <Z units="km">2.7560248086580206E+03</Z>
          <X_DOT units="km/s">-1.6966718108866988E-01</X_DOT>
          <Y_DOT units="km/s">1.6211839062055917E+00</Y_DOT>
          <Z_DOT units="km/s">2.4891803856707924E-01</Z_DOT>
          <X_DDOT units="km/s**2">-2.198311915278841E-04</X_DDOT>
          <Y_DDOT units="km/s**2">-4.5654674693425885E-05</Y_DDOT>
          <Z_DDOT units="km/s**2">-4.792131334529402E-04</Z_DDOT>
        </stateVector>
        <stateVector>
          <EPOCH>2025-11-09T00:14:00.000000000</EPOCH>
          <X units="km">1.2538287496585308E+03</X>
          <Y units="km">3.601975656058418E+02</Y>
          <Z units="km">2.7701008754576165E+03</Z>
          <X_DOT units="km/s">-1.8268661339756204E-01</X_DOT>
          <Y_DOT units="km/s">1.6179678012008835E+00</Y_DOT>
          <Z_DOT units="km/s">2.2034550933603214E-01</Z_DOT>
          <X_DDOT units="km/s**2">-2.1411158459366136E-04</X_DDOT>
          <Y_DDOT units="km/s**2">-6.143655335925501E-05</Y_DDOT>
          <Z_DDOT units="km/s**2">-4.7308201821403423E-04</Z_DDOT>
        </stateVector>
        <stateVector>
          <EPOCH>2025-11-09T00:15:00.000000000</EPOCH>
          <X units="km">1.2424856813976911E+03</X>
          <Y units="km">4.571558892975024E+02</Y>
          <Z units="km">2.7824740583847445E+03</Z>
          <X_DOT units="km/s">-1.9535634811635455E-01</X_DOT>
          <Y_DOT units="km/s">1.6138254704015744E+00</Y_DOT>
          <Z_DOT units="km/s">1.9216228925485325E-01</Z_DOT>
          <X_DDOT units="km/s**2">-2.081808214817822E-04</X_DDOT>
          <Y_DDOT units="km/s**2">-7.65209020701922E-05</Y_DDOT>
          <Z_DDOT units="km/s**2">-4.662462593021179E-04</Z_DDOT>
        </stateVector>
        <stateVector>
          <EPOCH>2025-11-09T00:16:00.000000000</EPOCH>
          <X units="km">1.230393215146301E+03</X>
          <Y units="km">5.538389503923336E+02</Y>
          <Z units="km">2.793168945607226E+03</Z>
          <X_DOT units="km/s">-2.07664797915988E-01</X_DOT>
          <Y_DOT units="km/s">1.608799607037346E+00</Y_DOT>
          <Z_DOT units="km/s">1.644086955997381E-01</Z_DOT>
          <X_DDOT units="km/s**2">-2.0207512473045083E-04</X_DDOT>
          <Y_DDOT units="km/s**2">-9.088331474151749E-05</Y_DDOT>
          <Z_DDOT units="km/s**2">-4.5877292067324466E-04</Z_DDOT>
        </stateVector>
        <stateVector>
          <EPOCH>2025-11-09T00:17:00.000000000</EPOCH>
          <X units="km">1.2175733198888463E+03</X>
          <Y units="km">6.501950572015563E+02</Y>
          <Z units="km">2.8022124217636115E+03</Z>
          <X_DOT units="km/s">-2.196026002196762E-01</X_DOT>
          <Y_DOT units="km/s">1.6029345157966368E+00</Y_DOT>
          <Z_DOT units="km/s">1.3712096866256724E-01</Z_DOT>
          <X_DDOT units="km/s**2">-1.95831284762489E-04</X_DDOT>
          <Y_DDOT units="km/s**2">-1.044935692106312E-04</Y_DDOT>
          <Z_DDOT units="km/s**2">-4.5072808761917443E-04</Z_DDOT>
        </stateVector>
        <stateVector>
          <EPOCH>2025-11-09T00:18:00.000000000</EPOCH>
          <X units="km">1.2040484637655497E+03</X>
          <Y units="km">7.461752156808174E+02</Y>
          <Z units="km">2.809633428958848E+03</Z>
          <X_DOT units="km/s">-2.3116243480061706E-01</X_DOT>
          <Y_DOT units="km/s">1.596275613345188E+00</Y_DOT>
          <Z_DOT units="km/s">1.1033146870412412E-01</Z_DOT>
          <X_DDOT units="km/s**2">-1.8948158045105817E-04</X_DDOT>
          <Y_DDOT units="km/s**2">-1.1734209302386578E-04</Y_DDOT>
          <Z_DDOT units="km/s**2">-4.4217607363082023E-04</Z_DDOT>
        </stateVector>
        <stateVector>
          <EPOCH>2025-11-09T00:19:00.000000000</EPOCH>
          <X units="km">1.1898414960282706E+03</X>
          <Y units="km">8.417331740161246E+02</Y>
          <Z units="km">2.815462735149247E+03</Z>
          <X_DOT units="km/s">-2.4233891816439856E-01</X_DOT>
          <Y_DOT units="km/s">1.5888688906959587E+00</Y_DOT>
          <Z_DOT units="km/s">8.406869717573522E-02</Z_DOT>
          <X_DDOT units="km/s**2">-1.8305829066940077E-04</X_DDOT>
          <Y_DDOT units="km/s**2">-1.2941931372763488E-04</Y_DDOT>
          <Z_DDOT units="km/s**2">-4.3318119219914436E-04</Z_DDOT>
        </stateVector>
        <stateVector>
          <EPOCH>2025-11-09T00:20:00.000000000</EPOCH>
          <X units="km">1.1749755308365605E+03</X>
          <Y units="km">9.368254570846821E+02</Y>
          <Z units="km">2.819732702613915E+03</Z>
          <X_DOT units="km/s">-2.531286035490018E-01</X_DOT>
          <Y_DOT units="km/s">1.58076091320913E+00</Y_DOT>
          <Z_DOT units="km/s">5.835729671927327E-02</Z_DOT>
          <X_DDOT units="km/s**2">-1.765936942906508E-04</X_DDOT>
          <Y_DDOT units="km/s**2">-1.4071565886828194E-04</Y_DDOT>
          <Z_DDOT units="km/s**2">-4.2380775681511096E-04</Z_DDOT>
        </stateVector>
        <stateVector>
          <EPOCH>2025-11-09T00:21:00.000000000</EPOCH>
          <X units="km">1.159473833829376E+03</X>
          <Y units="km">1.0314113927048324E+03</Y>
          <Z units="km">2.8224770591963707E+03</Z>
          <X_DOT units="km/s">-2.6352983373703165E-01</X_DOT>
          <Y_DOT units="km/s">1.571998369440922E+00</Y_DOT>
          <Z_DOT units="km/s">3.321819217636436E-02</Z_DOT>
          <X_DDOT units="km/s**2">-1.7011442620979214E-04</X_DDOT>
          <Y_DDOT units="km/s**2">-1.512397407433312E-04</Y_DDOT>
          <Z_DDOT units="km/s**2">-4.1411500499122655E-04</Z_DDOT>
        </stateVector>
        <stateVector>
          <EPOCH>2025-11-09T00:22:00.000000000</EPOCH>
          <X units="km">1.1433597208368313E+03</X>
          <Y units="km">1.1254530956476862E+03</Y>
          <Z units="km">2.8237306792962067E+03</Z>
          <X_DOT units="km/s">-2.7354260476112756E-01</X_DOT>
          <Y_DOT units="km/s">1.5626275036118743E+00</Y_DOT>
          <Z_DOT units="km/s">8.668665143544622E-03</Z_DOT>
          <X_DDOT units="km/s**2">-1.6364866147646878E-04</X_DDOT>
          <Y_DDOT units="km/s**2">-1.609958580211334E-04</Y_DDOT>
          <Z_DDOT units="km/s**2">-4.041638020064641E-04</Z_DDOT>
        </stateVector>
        <stateVector>
          <EPOCH>2025-11-09T00:23:00.000000000</EPOCH>
          <X units="km">1.126656462121197E+03</X>
          <Y units="km">1.2189154388562178E+03</Y>
          <Z units="km">2.823529371712218E+03</Z>
          <X_DOT units="km/s">-2.8316837589918964E-01</X_DOT>
          <Y_DOT units="km/s">1.5526938901153446E+00</Y_DOT>
          <Z_DOT units="km/s">-1.5277330504518154E-02</Z_DOT>
          <X_DDOT units="km/s**2">-1.5721803599226766E-04</X_DDOT>
          <Y_DDOT units="km/s**2">-1.7000079345096508E-04</Y_DDOT>
          <Z_DDOT units="km/s**2">-3.940059210269585E-04</Z_DDOT>
        </stateVector>
        <stateVector>
          <EPOCH>2025-11-09T00:24:00.000000000</EPOCH>
          <X units="km">1.1093872014434456E+03</X>
          <Y units="km">1.311765999528055E+03</Y>
          <Z units="km">2.8219096892839805E+03</Z>
          <X_DOT units="km/s">-2.924099045832123E-01</X_DOT>
          <Y_DOT units="km/s">1.542242096379728E+00</Y_DOT>
          <Z_DOT units="km/s">-3.860894728311917E-02</Z_DOT>
          <X_DDOT units="km/s**2">-1.5084418565874427E-04</X_DDOT>
          <Y_DDOT units="km/s**2">-1.7827132978218696E-04</Y_DDOT>
          <Z_DDOT units="km/s**2">-3.836931352188768E-04</Z_DDOT>
        </stateVector>
        <stateVector>
          <EPOCH>2025-11-09T00:25:00.000000000</EPOCH>
          <X units="km">1.0915748781740067E+03</X>
          <Y units="km">1.4039749986975822E+03</Y>
          <Z units="km">2.8189087425084542E+03</Z>
          <X_DOT units="km/s">-3.0127124639928456E-01</X_DOT>
          <Y_DOT units="km/s">1.5313156828684648E+00</Y_DOT>
          <Z_DOT units="km/s">-6.1318444097530204E-02</Z_DOT>
          <X_DDOT units="km/s**2">-1.445487463775115E-04</X_DDOT>
          <Y_DDOT units="km/s**2">-1.8582424976410478E-04</Y_DDOT>
          <Z_DDOT units="km/s**2">-3.7327721774824096E-04</Z_DDOT>
        </stateVector>
        <stateVector>
          <EPOCH>2025-11-09T00:26:00.000000000</EPOCH>
          <X units="km">1.0732421520627826E+03</X>
          <Y units="km">1.495515236922553E+03</Y>
          <Z units="km">2.814564017295677E+03</Z>
          <X_DOT units="km/s">-3.097576057828144E-01</X_DOT>
          <Y_DOT units="km/s">1.5199569816254584E+00</Y_DOT>
          <Z_DOT units="km/s">-8.340095487604918E-02</Z_DOT>
          <X_DDOT units="km/s**2">-1.3834712955004672E-04</X_DDOT>
          <Y_DDOT units="km/s**2">-1.9268568313684795E-04</Y_DDOT>
          <Z_DDOT units="km/s**2">-3.628003388811111E-04</Z_DDOT>
        </stateVector>
        <stateVector>
          <EPOCH>2025-11-09T00:27:00.000000000</EPOCH>
          <X units="km">1.05441134345013E+03</X>
          <Y units="km">1.5863620066878235E+03</Y>
          <Z units="km">2.808913216510422E+03</Z>
          <X_DOT units="km/s">-3.178750909484984E-01</X_DOT>
          <Y_DOT units="km/s">1.5082067341982365E+00</Y_DOT>
          <Z_DOT units="km/s">-1.0485410826366922E-01</Z_DOT>
          <X_DDOT units="km/s**2">-1.3225496288298838E-04</X_DDOT>
          <Y_DDOT units="km/s**2">-1.9888045119998182E-04</Y_DDOT>
          <Z_DDOT units="km/s**2">-3.5230463503385157E-04</Z_DDOT>
        </stateVector>
        <stateVector>
          <EPOCH>2025-11-09T00:28:00.000000000</EPOCH>
          <X units="km">1.0351043804932698E+03</X>
          <Y units="km">1.676492998436836E+03</Y>
          <Z units="km">2.8019941138919704E+03</Z>
          <X_DOT units="km/s">-3.256306331840281E-01</X_DOT>
          <Y_DOT units="km/s">1.4961041013522126E+00</Y_DOT>
          <Z_DOT units="km/s">-1.2567785421840192E-01</Z_DOT>
          <X_DDOT units="km/s**2">-1.2628438897867378E-04</X_DDOT>
          <Y_DDOT units="km/s**2">-2.044365257253139E-04</Y_DDOT>
          <Z_DDOT units="km/s**2">-3.418260881011035E-04</Z_DDOT>
        </stateVector>
        <stateVector>
          <EPOCH>2025-11-09T00:28:48.000000000</EPOCH>
          <X units="km">1.0193304363885181E+03</X>
          <Y units="km">1.748068910084802E+03</Y>
          <Z units="km">2.7955710023071994E+03</Z>
          <X_DOT units="km/s">-3.3157959099831163E-01</X_DOT>
          <Y_DOT units="km/s">1.4861935221774725E+00</Y_DOT>
          <Z_DOT units="km/s">-1.4188502225281377E-01</Z_DOT>
          <X_DDOT units="km/s**2">-1.2160363647310289E-04</X_DDOT>
          <Y_DDOT units="km/s**2">-2.0844032302948098E-04</Y_DDOT>
          <Z_DDOT units="km/s**2">-3.334797833665379E-04</Z_DDOT>
        </stateVector>
      </data>
    </segment>
  </body>
</oem>
