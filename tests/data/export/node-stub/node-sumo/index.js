// Test stand-in for the npm package node-sumo, found through NODE_PATH by
// tests/export_node.sh: the same createClient / connect / forward / left /
// right / stop calls, which print what they were asked instead of driving
// a robot. setTimeout is replaced so a program's waits are printed and run
// at once: the test checks the timings without waiting for them.
'use strict';

var lines = [];
function log(line) { lines.push(line); }

global.setTimeout = function (fn, ms) {
  var timer = { cancelled: false };
  log('wait ' + ms);
  setImmediate(function () { if (!timer.cancelled) fn(); });
  return timer;
};
global.clearTimeout = function (timer) {
  if (timer) timer.cancelled = true;
  log('cancel');
};
process.on('exit', function (code) {
  log('exit ' + code);
  process.stdout.write(lines.join('\n') + '\n');
});

function Client() {}
Client.prototype.connect = function (callback) { log('connect'); callback(); };
['forward', 'backward', 'left', 'right'].forEach(function (name) {
  Client.prototype[name] = function (speed) { log(name + ' ' + speed); };
});
Client.prototype.stop = function () { log('stop'); };

exports.createClient = function () { log('createClient'); return new Client(); };
