// Sends real TUIO bundles over UDP to 127.0.0.1:PORT, built with the npm `osc` package (an OSC
// implementation that is not liblo), for tests/input/tuio_test.cpp.
//   node send_tuio.js PORT        TUIO 1.1 cursors (with a late frame), an object and a blob,
//                                 then TUIO 2.0 pointers with pressure
//   node send_tuio.js --write DIR the same bundles as files (the fuzz target's corpus)
// Between bundles it waits 10 ms, as a tracker at 100 Hz would.
"use strict";
const dgram = require("dgram");
const osc = require("osc");

const writeDir = process.argv[2] === "--write" ? process.argv[3] : null;
const port = Number(process.argv[2]);
if (!writeDir && !(port > 0 && port < 65536)) {
    console.error("usage: node send_tuio.js PORT | --write DIR");
    process.exit(2);
}

const f = (value) => ({ type: "f", value });
const i = (value) => ({ type: "i", value });
const s = (value) => ({ type: "s", value });
const msg = (address, ...args) => ({ address, args });
const bundle = (...packets) => ({ timeTag: osc.timeTag(0), packets });

// TUIO 1.1: source, alive, set..., fseq per profile.
const cur = (fseq, alive, sets) =>
    bundle(msg("/tuio/2Dcur", s("source"), s("npr-test@127.0.0.1")), msg("/tuio/2Dcur", s("alive"), ...alive.map(i)),
           ...sets.map(([id, x, y]) => msg("/tuio/2Dcur", s("set"), i(id), f(x), f(y), f(0), f(0), f(0))),
           msg("/tuio/2Dcur", s("fseq"), i(fseq)));
const obj = (fseq, alive, sets) =>
    bundle(msg("/tuio/2Dobj", s("alive"), ...alive.map(i)),
           ...sets.map(([id, cls, x, y]) => msg("/tuio/2Dobj", s("set"), i(id), i(cls), f(x), f(y), f(0.5), f(0), f(0), f(0), f(0), f(0))),
           msg("/tuio/2Dobj", s("fseq"), i(fseq)));
const blb = (fseq, alive, sets) =>
    bundle(msg("/tuio/2Dblb", s("alive"), ...alive.map(i)),
           ...sets.map(([id, x, y]) => msg("/tuio/2Dblb", s("set"), i(id), f(x), f(y), f(0), f(0.1), f(0.1), f(0.01), f(0), f(0), f(0), f(0), f(0))),
           msg("/tuio/2Dblb", s("fseq"), i(fseq)));
// TUIO 2.0: frm, ptr..., alv.
const t2 = (frame, alive, ptrs) =>
    bundle(msg("/tuio2/frm", i(frame), { type: "t", value: { raw: [0, 0] } }, s("npr-test2"), i((1920 << 16) | 1080)),
           ...ptrs.map(([id, x, y, press]) => msg("/tuio2/ptr", i(id), i(0), i(0), f(x), f(y), f(0), f(0), f(0.01), f(press))),
           msg("/tuio2/alv", ...alive.map(i)));

const script = [
    cur(1, [10], [[10, 0.2, 0.3]]),
    cur(2, [10], [[10, 0.25, 0.3]]),
    cur(3, [10, 11], [[10, 0.3, 0.3], [11, 0.6, 0.6]]),
    cur(2, [10, 11], [[10, 0.9, 0.9], [11, 0.9, 0.9]]), // late: dropped
    cur(4, [11], [[11, 0.65, 0.6]]),
    cur(5, [], []),
    obj(6, [20], [[20, 5, 0.5, 0.5]]),
    obj(7, [], []),
    blb(8, [30], [[30, 0.1, 0.9]]),
    blb(9, [], []),
    t2(1, [40], [[40, 0.4, 0.4, 0.7]]),
    t2(2, [40], [[40, 0.45, 0.4, 0.8]]),
    t2(3, [], []),
];

if (writeDir) {
    const fs = require("fs");
    script.forEach((b, k) => fs.writeFileSync(`${writeDir}/bundle_${String(k).padStart(2, "0")}`, Buffer.from(osc.writePacket(b))));
    process.exit(0);
}

const socket = dgram.createSocket("udp4");
let n = 0;
const next = () => {
    if (n === script.length) {
        socket.close();
        return;
    }
    const bytes = Buffer.from(osc.writePacket(script[n++]));
    socket.send(bytes, port, "127.0.0.1", (err) => {
        if (err) {
            console.error(err.message);
            process.exit(1);
        }
        setTimeout(next, 10);
    });
};
next();
