keyray: 1
render: {view: agx, look: high-contrast}
